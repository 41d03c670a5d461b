// LECOM codec against the byte fixtures of docs/reference/lecom-protocol.md §2 (worked examples
// and the Lenze 2102 / motrona manual examples with their printed BCC values).
#include <algorithm>
#include <catch2/catch.hpp>

#include "daq/lenze/protocol.hpp"

using namespace rheo::daq::lenze;

namespace {
Reply decode_reply(const Bytes& bytes) {
  ReplyDecoder decoder;
  ReplyDecoder::Status status = ReplyDecoder::Status::incomplete;
  for (std::uint8_t b : bytes) status = decoder.feed(b);
  INFO(decoder.error());
  REQUIRE(status == ReplyDecoder::Status::complete);
  return decoder.reply();
}

std::vector<DecodedRequest> decode_requests(const Bytes& bytes) {
  RequestDecoder decoder;
  std::vector<DecodedRequest> out;
  for (std::uint8_t b : bytes)
    if (auto r = decoder.feed(b)) out.push_back(*r);
  return out;
}

Reply value_reply(int code, Value v) {
  Reply r;
  r.kind = ReplyKind::value;
  r.code = {code};
  r.value = std::move(v);
  return r;
}
}  // namespace

TEST_CASE("worked example 1: write C0046 = 25.5 Hz to address 01", "[lenze][protocol]") {
  Bytes expected{0x04, 0x30, 0x31, 0x02, 0x34, 0x36, 0x32, 0x35, 0x2E, 0x35, 0x03, 0x1D};
  CHECK(encode(WriteRequest{1, {46}, Value::decimal(25.5)}) == expected);
  auto requests = decode_requests(expected);
  REQUIRE(requests.size() == 1);
  CHECK(requests[0].kind == DecodedRequest::Kind::write);
  CHECK(requests[0].address == 1);
  CHECK(requests[0].code.code == 46);
  CHECK(requests[0].value.ten_thousandths == 255000);
  CHECK(encode(Reply{ReplyKind::ack, {}, {}}) == Bytes{0x06});
}

TEST_CASE("worked example 2: read C0050, reply 25.3 Hz", "[lenze][protocol]") {
  CHECK(encode(ReadRequest{1, {50}}) == Bytes{0x04, 0x30, 0x31, 0x35, 0x30, 0x05});
  Bytes reply{0x02, 0x35, 0x30, 0x32, 0x35, 0x2E, 0x33, 0x03, 0x1C};
  CHECK(encode(value_reply(50, Value::decimal(25.3))) == reply);
  Reply r = decode_reply(reply);
  CHECK(r.kind == ReplyKind::value);
  CHECK(r.code.code == 50);
  CHECK(r.value.number() == Approx(25.3).margin(1e-12));
}

TEST_CASE("worked example 3: read C0150, hex reply H8600", "[lenze][protocol]") {
  CHECK(encode(ReadRequest{1, {150}}) == Bytes{0x04, 0x30, 0x31, 0x3F, 0x30, 0x05});
  Bytes reply{0x02, 0x3F, 0x30, 0x48, 0x38, 0x36, 0x30, 0x30, 0x03, 0x4A};
  CHECK(encode(value_reply(150, Value::hex_word(0x8600))) == reply);
  Reply r = decode_reply(reply);
  CHECK(r.value.format == Value::Format::hex);
  CHECK(r.value.hex == 0x8600u);
  CHECK(r.value.hex_digits == 4);
}

TEST_CASE("manual examples with their BCC values", "[lenze][protocol]") {
  SECTION("C11 = 95.2 to address 34 [2102 p.55]") {
    CHECK(encode(WriteRequest{34, {11}, Value::decimal(95.2)}) ==
          Bytes{0x04, 0x33, 0x34, 0x02, 0x31, 0x31, 0x39, 0x35, 0x2E, 0x32, 0x03, 0x13});
  }
  SECTION("reply C46 = 35.4 ends 03 1D [2102 p.54]") {
    Bytes reply = encode(value_reply(46, Value::decimal(35.4)));
    CHECK(reply == Bytes{0x02, 0x34, 0x36, 0x33, 0x35, 0x2E, 0x34, 0x03, 0x1D});
  }
  SECTION("reply C68 = H0900 ends 03 4C [2102 p.54]") {
    Bytes reply = encode(value_reply(68, Value::hex_word(0x0900)));
    CHECK(reply == Bytes{0x02, 0x36, 0x38, 0x48, 0x30, 0x39, 0x30, 0x30, 0x03, 0x4C});
    CHECK(decode_reply(reply).value.hex == 0x0900u);
  }
  SECTION("broadcast C40 = 0 [2102 p.56]") {
    CHECK(encode(WriteRequest{0, {40}, Value::decimal(0)}) ==
          Bytes{0x04, 0x30, 0x30, 0x02, 0x34, 0x30, 0x30, 0x03, 0x37});
    CHECK(is_group_address(0));
    CHECK(is_group_address(30));
    CHECK_FALSE(is_group_address(31));
  }
  SECTION("C46 parity-error reply 02 34 36 3F 03 3E") {
    Bytes reply{0x02, 0x34, 0x36, 0x3F, 0x03, 0x3E};
    CHECK(encode(Reply{ReplyKind::check_error, {46}, {}}) == reply);
    Reply r = decode_reply(reply);
    CHECK(r.kind == ReplyKind::check_error);
    CHECK(r.code.code == 46);
  }
  SECTION("motrona FM210: EOT 1 1 STX 6 7 1 ETX, BCC 33h") {
    CHECK(encode(WriteRequest{11, {67}, Value::decimal(1)}) ==
          Bytes{0x04, 0x31, 0x31, 0x02, 0x36, 0x37, 0x31, 0x03, 0x33});
  }
}

TEST_CASE("code characters of standard and extended addressing", "[lenze][protocol]") {
  auto chars = GENERATE(table<int, const char*>({{46, "46"},
                                                 {0, "00"},
                                                 {9, "09"},
                                                 {105, ":5"},
                                                 {125, "<5"},
                                                 {126, "<6"},
                                                 {135, "=5"},
                                                 {150, "?0"},
                                                 {161, "@1"},
                                                 {162, "@2"},
                                                 {200, "D0"},
                                                 {248, "H8"},
                                                 {249, "H9"},
                                                 {1002, "E<"}}));
  CodeRef code{std::get<0>(chars)};
  CHECK(encode_code(code) == std::get<1>(chars));
  REQUIRE(decode_code(std::get<1>(chars)).has_value());
  CHECK(decode_code(std::get<1>(chars))->code == code.code);
}

TEST_CASE("extended addressing: C1002/0 is !03EA00", "[lenze][protocol]") {
  CHECK(encode_code({1002, 0, true}) == "!03EA00");
  CHECK(encode_code({150, 3}) == "!009603");
  CHECK(encode_code({6230}) == "!185600");  // beyond standard addressing
  auto c = decode_code("!03EA07");
  REQUIRE(c);
  CHECK(c->code == 1002);
  CHECK(c->subcode == 7);
  CHECK_FALSE(decode_code("!03ea00"));  // the manual asks for upper-case A-F
  CHECK_FALSE(decode_code("!03EA0"));
  CHECK(encode(ReadRequest{1, {1002, 0, true}}) == Bytes{0x04, 0x30, 0x31, '!', '0', '3', 'E', 'A', '0', '0', 0x05});
}

TEST_CASE("every standard code round-trips through C1 C2 and no two share characters", "[lenze][protocol]") {
  std::vector<std::string> seen;
  for (int code = 0; code <= max_standard_code; ++code) {
    std::string chars = encode_code({code});
    REQUIRE(chars.size() == 2);
    auto back = decode_code(chars);
    REQUIRE(back);
    REQUIRE(back->code == code);
    seen.push_back(chars);
  }
  std::sort(seen.begin(), seen.end());
  CHECK(std::adjacent_find(seen.begin(), seen.end()) == seen.end());
  CHECK_FALSE(decode_code(std::string{static_cast<char>(48 + 79), '0'}));  // C1 beyond 78
  CHECK_THROWS_AS(encode_code({65536, 0, true}), ProtocolError);
}

TEST_CASE("code labels", "[lenze][protocol]") {
  CHECK(parse_code_label("C0050").code == 50);
  CHECK(parse_code_label("c11").code == 11);
  CHECK(parse_code_label("150").code == 150);
  CodeRef sub = parse_code_label("C1002/3");
  CHECK(sub == CodeRef{1002, 3, true});
  CHECK(parse_code_label("!03EA00") == CodeRef{1002, 0, true});
  CHECK(code_label({46}) == "C0046");
  CHECK(code_label({1002, 3, true}) == "C1002/3");
  CHECK_THROWS_WITH(parse_code_label("C00x0"), Catch::Contains("non-digit 'x'"));
  CHECK_THROWS_WITH(parse_code_label("C1002/300"), Catch::Contains("above 255"));
  CHECK_THROWS_AS(parse_code_label(""), ProtocolError);
}

TEST_CASE("VD decimal values", "[lenze][protocol]") {
  CHECK(encode_value(Value::decimal(1)) == "1");  // "send 1, not 1."
  CHECK(encode_value(Value::decimal(0)) == "0");
  CHECK(encode_value(Value::decimal(-12.25)) == "-12.25");
  CHECK(encode_value(Value::decimal(150.4)) == "150.4");
  CHECK(encode_value(Value::decimal(0.0001)) == "0.0001");
  CHECK(encode_value(Value::fixed(max_decimal_ten_thousandths)) == "214748.3647");
  CHECK(encode_value(Value::fixed(min_decimal_ten_thousandths)) == "-214748.3648");
  CHECK(decode_value("25.50").ten_thousandths == 255000);
  CHECK(decode_value("-0.5").ten_thousandths == -5000);
  CHECK(decode_value("214748.3647").ten_thousandths == max_decimal_ten_thousandths);
  CHECK_THROWS_WITH(decode_value("214748.3648"), Catch::Contains("outside the VD range"));
  CHECK_THROWS_WITH(decode_value("1234567"), Catch::Contains("at most 6 integer digits"));
  CHECK_THROWS_WITH(decode_value("1.23456"), Catch::Contains("at most 4 decimals"));
  CHECK_THROWS_WITH(decode_value("1."), Catch::Contains("a decimal after '.'"));
  CHECK_THROWS_WITH(decode_value("-"), Catch::Contains("character 2"));
  CHECK_THROWS_WITH(decode_value("1,5"), Catch::Contains("',' (0x2C)"));
  CHECK_THROWS_AS(Value::decimal(300000), ProtocolError);
}

TEST_CASE("VH, VS and VO values", "[lenze][protocol]") {
  CHECK(encode_value(Value::hex_value(0x5A, 2)) == "H5A");
  CHECK(encode_value(Value::hex_value(0xDEADBEEF, 8)) == "HDEADBEEF");
  CHECK(decode_value("H0900").hex == 0x0900u);
  CHECK_THROWS_WITH(decode_value("H090"), Catch::Contains("2, 4 or 8 hex digits"));
  CHECK_THROWS_WITH(decode_value("H09g0"), Catch::Contains("upper-case hex digit"));
  CHECK_THROWS_AS(Value::hex_value(0x100, 2), ProtocolError);
  Value id = decode_value("S82EV 1.2");
  CHECK(id.format == Value::Format::string);
  CHECK(id.text == "82EV 1.2");
  CHECK(encode_value(id) == "S82EV 1.2");
  Value block = decode_value("O0102FF");
  CHECK(block.octets == Bytes{0x01, 0x02, 0xFF});
  CHECK(encode_value(block) == "O0102FF");
  CHECK_THROWS_AS(decode_value("O012"), ProtocolError);
  CHECK_THROWS_AS(decode_value(""), ProtocolError);
}

TEST_CASE("reply decoder: unknown code, NAK, damaged replies", "[lenze][protocol]") {
  Reply unknown = decode_reply(Bytes{0x02, 0x39, 0x39, 0x04});
  CHECK(unknown.kind == ReplyKind::unknown_code);
  CHECK(unknown.code.code == 99);
  CHECK(encode(Reply{ReplyKind::unknown_code, {99}, {}}) == Bytes{0x02, 0x39, 0x39, 0x04});
  CHECK(decode_reply(Bytes{0x15}).kind == ReplyKind::nak);

  ReplyDecoder d;
  Bytes wrong_bcc{0x02, 0x35, 0x30, 0x32, 0x35, 0x2E, 0x33, 0x03, 0x1D};
  ReplyDecoder::Status s = ReplyDecoder::Status::incomplete;
  for (auto b : wrong_bcc) s = d.feed(b);
  CHECK(s == ReplyDecoder::Status::malformed);
  CHECK_THAT(d.error(), Catch::Contains("BCC 0x1D, expected 0x1C"));

  d.reset();
  CHECK(d.feed(0x41) == ReplyDecoder::Status::malformed);
  CHECK_THAT(d.error(), Catch::Contains("expected ACK, NAK or STX"));

  d.reset();
  Bytes two{0x06, 0x06};
  std::size_t used = 0;
  CHECK(d.feed(two, &used) == ReplyDecoder::Status::complete);
  CHECK(used == 1);
}

TEST_CASE("request decoder: resynchronises on EOT, reports bad writes, ignores noise", "[lenze][protocol]") {
  Bytes stream{'x', 0x06, 0x04, 0x30};  // noise, then a telegram cut short
  Bytes read = encode(ReadRequest{12, {54}});
  stream.insert(stream.end(), read.begin(), read.end());
  Bytes write = encode(WriteRequest{12, {40}, Value::decimal(1)});
  Bytes bad = write;
  bad.back() ^= 0x01;
  stream.insert(stream.end(), bad.begin(), bad.end());
  Bytes garbage_value{0x04, 0x31, 0x32, 0x02, '4', '0', '?', 0x03};
  garbage_value.push_back(block_check(std::span(garbage_value).subspan(4)));
  stream.insert(stream.end(), garbage_value.begin(), garbage_value.end());
  stream.insert(stream.end(), write.begin(), write.end());

  RequestDecoder decoder;
  std::vector<DecodedRequest> got;
  for (auto b : stream)
    if (auto r = decoder.feed(b)) got.push_back(*r);
  REQUIRE(got.size() == 4);
  CHECK(got[0].kind == DecodedRequest::Kind::read);
  CHECK(got[0].address == 12);
  CHECK(got[0].code.code == 54);
  CHECK(got[1].kind == DecodedRequest::Kind::bad_write);
  CHECK_THAT(got[1].problem, Catch::Contains("BCC"));
  CHECK(got[2].kind == DecodedRequest::Kind::bad_write);
  CHECK_THAT(got[2].problem, Catch::Contains("value field '?'"));
  CHECK(got[3].kind == DecodedRequest::Kind::write);
  CHECK(got[3].value.ten_thousandths == 10000);
  CHECK(decoder.garbled() == 1);  // the cut-short telegram
}

TEST_CASE("a BCC byte equal to EOT is not a resynchronisation", "[lenze][protocol]") {
  // Find a write whose BCC is 0x04 and check it still decodes as one telegram.
  for (int tenth = 0; tenth < 100000; ++tenth) {
    Bytes t = encode(WriteRequest{1, {46}, Value::fixed(tenth * 1000)});
    if (t.back() != ctl::eot) continue;
    auto requests = decode_requests(t);
    REQUIRE(requests.size() == 1);
    CHECK(requests[0].kind == DecodedRequest::Kind::write);
    CHECK(requests[0].value.ten_thousandths == tenth * 1000);
    return;
  }
  FAIL("no value with BCC 0x04 found");
}
