#include <catch2/catch.hpp>
#include <string>
#include <vector>

#include "daq/spider8/protocol.hpp"

using namespace rheo::daq::spider8;
using Bytes = std::vector<std::uint8_t>;

namespace {
Bytes bytes_of(const std::string& s) { return Bytes(s.begin(), s.end()); }
}  // namespace

TEST_CASE("command lines match the reference's worked example byte for byte (§8)") {
  CHECK(bytes_of(command::est()) == Bytes{0x45, 0x53, 0x54, 0x3F, 0x0A});
  CHECK(bytes_of(command::asa(0, asa_mode::full_bridge, 700)) ==
        Bytes{0x41, 0x53, 0x41, 0x30, 0x2C, 0x33, 0x35, 0x30, 0x2C, 0x37, 0x30, 0x30, 0x0A});
  CHECK(bytes_of(command::omb_query(10)) == Bytes{0x4F, 0x4D, 0x42, 0x3F, 0x31, 0x30, 0x0A});
  CHECK(command::act(all_channels, act_mode::passive) == "ACT100,6200\n");
  CHECK(command::act(1, act_mode::measure_and_tare) == "ACT1,6203\n");
  CHECK(command::icr(6308) == "ICR6308\n");
  CHECK(command::asf(Filter::bessel, 941) == "ASF142,941\n");
  CHECK(command::msv(10, 1, trigger_now, 1) == "MSV10,1,6100,1\n");
  CHECK(command::msv_query() == "MSV?\n");
  CHECK(command::tar() == "TAR\n");
  CHECK(command::stp() == "STP\n");
  CHECK(command::bdr(1415) == "BDR1415\n");
  CHECK(command::bdp(false) == "BDP1350\n");
}

TEST_CASE("device replies end in CR LF (§8)") {
  CHECK(bytes_of(reply::number(10000)) == Bytes{0x31, 0x30, 0x30, 0x30, 0x30, 0x0D, 0x0A});
  CHECK(bytes_of(reply::ok()) == Bytes{0x30, 0x0D, 0x0A});
  CHECK(reply::quoted("HBM,Spider8-55/01,F00197,P24") == "\"HBM,Spider8-55/01,F00197,P24\"\r\n");
}

TEST_CASE("the worked example's measurement block decodes to 0.150 and -20.0 mV/V (§8)") {
  // 10 rows of ch0 = 1250, ch1 = -4000: 2 * 20 + 4 = 44 bytes.
  Bytes block{0x23, 0x30};
  for (int row = 0; row < 10; ++row) block.insert(block.end(), {0xE2, 0x04, 0x60, 0xF0});
  block.insert(block.end(), {0x0D, 0x0A});
  REQUIRE(block.size() == 44);
  const auto frame = take_block(block, 20);
  REQUIRE(frame.framing == Framing::complete);
  CHECK(frame.consumed == 44);
  CHECK(frame.values[0] == 1250);
  CHECK(frame.values[1] == -4000);
  CHECK(frame.values[19] == -4000);
  CHECK(digits_to_mV_per_V(frame.values[0], 3) == Approx(0.150));
  CHECK(digits_to_mV_per_V(frame.values[1], 125) == Approx(-20.0));
  std::vector<std::int16_t> values(frame.values.begin(), frame.values.end());
  CHECK(reply::block(values) == block);
}

TEST_CASE("blocks are counted, never scanned: CR, LF and '#' inside the values are data") {
  // 0x0A0D = 2573, 0x2330 = 9008 ('#' '0'), 0x0A0A = 2570.
  const std::vector<std::int16_t> values{2573, 9008, 2570, -1, 32767, -32768};
  const auto block = reply::block(values);
  CHECK(block[2] == 0x0D);
  CHECK(block[3] == 0x0A);
  const auto frame = take_block(block, values.size());
  REQUIRE(frame.framing == Framing::complete);
  CHECK(frame.values == values);
  SECTION("one byte short is incomplete, not a shorter block") {
    const auto partial = take_block(std::span(block).first(block.size() - 1), values.size());
    CHECK(partial.framing == Framing::incomplete);
  }
  SECTION("a wrong tail is malformed and names the bytes") {
    auto bad = block;
    bad[bad.size() - 2] = 0x00;
    const auto f = take_block(bad, values.size());
    CHECK(f.framing == Framing::malformed);
    CHECK_THAT(f.problem, Catch::Contains("CR LF"));
  }
  SECTION("a block that does not start with #0 is malformed at once") {
    const Bytes refused{'?', '\r', '\n'};
    const auto f = take_block(refused, 3);
    CHECK(f.framing == Framing::malformed);
    CHECK_THAT(f.problem, Catch::Contains("0x3F"));
  }
}

TEST_CASE("signed 16-bit little-endian values (§5 Sign)") {
  CHECK(decode_value(0xFF, 0x7F) == 32767);
  CHECK(decode_value(0x00, 0x80) == -32768);
  CHECK(decode_value(0xFF, 0xFF) == -1);
  CHECK(decode_value(0x60, 0xF0) == -4000);
}

TEST_CASE("code tables (§4)") {
  CHECK(icr_code(50) == 6305);
  CHECK(icr_code(100) == 6308);
  CHECK(icr_code(3200) == 6318);
  CHECK(icr_code(9600) == 6320);
  CHECK_FALSE(icr_code(55));
  CHECK(icr_rate_hz(6319) == 4800.0);
  CHECK(cutoff_code(10) == 941);
  CHECK(cutoff_code(0.25) == 918);
  CHECK(cutoff_hz(971) == 1200.0);
  CHECK(bridge_range_code(125) == 702);
  CHECK(bridge_range_mV_per_V(701) == 12.0);
  CHECK(bridge_mode("half") == 351);
  CHECK(allowed_cutoffs_hz(50) == std::vector<double>{5, 2.5, 1, 0.5});
  CHECK(allowed_cutoffs_hz(100) == std::vector<double>{10, 5, 2.5, 1});
  CHECK(allowed_cutoffs_hz(5) == std::vector<double>{0.5, 0.25, 0.1});
  CHECK(allowed_cutoffs_hz(9600, true) == std::vector<double>{150});
  CHECK(allowed_cutoffs_hz(33).empty());
}

TEST_CASE("EST? codes carry their meaning (§2)") {
  CHECK(describe_code(10001) == "parity error");
  CHECK(describe_code(10003) == "unknown command");
  CHECK(describe_code(10011) == "measuring error");
  CHECK(describe_code(12345) == "unknown code 12345");
  CHECK(is_warning(10021));
  CHECK(is_warning(10025));
  CHECK(is_warning(10022));
  CHECK_FALSE(is_warning(10007));
}

TEST_CASE("reply parsers") {
  CHECK(parse_setup_reply("0").kind == SetupReply::Kind::ok);
  CHECK(parse_setup_reply("?").kind == SetupReply::Kind::refused);
  CHECK(parse_setup_reply("10021").code == 10021);
  CHECK_THROWS_WITH(parse_setup_reply("0x"), Catch::Contains("'0x'"));
  const auto status = parse_msv_status("6,10,0");
  CHECK(status.status == 6);
  CHECK(status.rows == 10);
  CHECK_THROWS_AS(parse_msv_status("7,1,0"), ProtocolError);
  CHECK_THROWS_AS(parse_msv_status("6,10"), ProtocolError);
  const auto aid = parse_aid("0,5051,1,5051,2,5052,3,5052,4,5053,5,5054,6,5050,7,5050,8,5055,9,5056");
  REQUIRE(aid.size() == 10);
  CHECK(aid[4] == std::pair{4, 5053});
  CHECK(aid[9] == std::pair{9, 5056});
  CHECK_THROWS_AS(parse_aid("0,5051,1"), ProtocolError);
  const auto id = parse_identity("\"HBM,Spider8-55/01,F00197,P24\"");
  CHECK(id.maker == "HBM");
  CHECK(id.type == "Spider8-55/01");
  CHECK(id.serial == "F00197");
  CHECK(id.firmware == "P24");
  CHECK_THROWS_AS(parse_identity("HBM"), ProtocolError);
}

TEST_CASE("the simulator's command parser follows the syntax rules (§1 Syntax)") {
  auto cmd = parse_command("asa 0, 350 ,700");
  REQUIRE(cmd);
  CHECK(cmd->name == "ASA");
  CHECK_FALSE(cmd->query);
  CHECK(cmd->params == std::vector<std::string>{"0", "350", "700"});
  cmd = parse_command("ASA?0,?");
  REQUIRE(cmd);
  CHECK(cmd->query);
  CHECK(cmd->params == std::vector<std::string>{"0", "?"});
  CHECK_FALSE(cmd->integer(1));
  cmd = parse_command("ICR6305.4");
  REQUIRE(cmd);
  CHECK(cmd->integer(0) == 6305);
  cmd = parse_command("EST?");
  REQUIRE(cmd);
  CHECK(cmd->query);
  CHECK(cmd->params.empty());
  CHECK_FALSE(parse_command("E1T?"));
  CHECK_FALSE(parse_command("xx"));
}

TEST_CASE("line framing survives garbage") {
  const Bytes stream{0x01, 0xFF, '0', '\r', '\n', '1', '0', '0', '0', '0', '\r', '\n', '6', ','};
  auto f = take_line(stream);
  CHECK(f.framing == Framing::malformed);
  CHECK(f.consumed == 5);
  f = take_line(std::span(stream).subspan(5));
  REQUIRE(f.framing == Framing::complete);
  CHECK(f.text == "10000");
  CHECK(f.consumed == 7);
  f = take_line(std::span(stream).subspan(12));
  CHECK(f.framing == Framing::incomplete);
  const Bytes bare_lf{'0', '\n'};
  CHECK(take_line(bare_lf).text == "0");
  const Bytes endless(300, 'A');
  CHECK(take_line(endless).framing == Framing::malformed);
}
