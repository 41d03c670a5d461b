// The run's records as types (run/events.hpp): the stored text of every event kind and status
// phase is fixed (existing stores and the live page read it), every kind survives kind → text →
// kind, and a payload's JSON is the object the engine wrote before the types existed.
#include <catch2/catch.hpp>
#include <set>

#include "run/events.hpp"

using namespace rheo;
using run::EventKind;

TEST_CASE("every event kind round-trips through its stored text, and the texts are the stored ones") {
  // The texts as stores written by earlier versions hold them: changing one breaks those stores.
  const std::vector<std::string> stored{"amplifier",
                                        "drive_enabled",
                                        "drive_stopped",
                                        "drive_inhibited",
                                        "drive_fault",
                                        "disk_space",
                                        "speed_set",
                                        "speed_not_reached",
                                        "speed_estimate",
                                        "prompt",
                                        "prompt_done",
                                        "note",
                                        "pause",
                                        "phase",
                                        "steady",
                                        "not_steady",
                                        "amplifier_warning",
                                        "amplifier_resync",
                                        "amplifier_reread",
                                        "amplifier_link_lost",
                                        "amplifier_link_restored",
                                        "amplifier_gap",
                                        "amplifier_overrun"};
  REQUIRE(stored.size() == static_cast<std::size_t>(run::last_event_kind) + 1);
  std::set<std::string> seen;
  for (int i = 0; i <= static_cast<int>(run::last_event_kind); ++i) {
    const auto kind = static_cast<EventKind>(i);
    const std::string text(run::to_string(kind));
    CHECK(text == stored[static_cast<std::size_t>(i)]);
    CHECK(seen.insert(text).second);  // no two kinds share a text
    const auto back = run::event_kind_from_string(text);
    REQUIRE(back);
    CHECK(*back == kind);
  }
  CHECK_FALSE(run::event_kind_from_string("aborted"));
  CHECK_FALSE(run::event_kind_from_string(""));
  CHECK_FALSE(run::event_kind_from_string("Steady"));
}

TEST_CASE("every status phase round-trips through its text") {
  const std::vector<std::string> shown{"idle", "work", "tare", "prompt", "pause", "done", "stopped"};
  REQUIRE(shown.size() == static_cast<std::size_t>(run::last_status_phase) + 1);
  for (int i = 0; i <= static_cast<int>(run::last_status_phase); ++i) {
    const auto phase = static_cast<run::StatusPhase>(i);
    CHECK(run::to_string(phase) == shown[static_cast<std::size_t>(i)]);
    const auto back = run::status_phase_from_string(run::to_string(phase));
    REQUIRE(back);
    CHECK(*back == phase);
  }
  CHECK_FALSE(run::status_phase_from_string("aborted"));  // a stopped run says "stopped"
}

TEST_CASE("event payloads are the JSON objects the engine stores, and read back") {
  using nlohmann::json;
  // The exact text (keys sorted, as nlohmann writes an object) of payloads stored before.
  CHECK(json(run::event::Steady{30, 21.5}).dump() == R"({"after_s":21.5,"setpoint_rpm":30.0})");
  CHECK(json(run::event::DriveFault{15, "OC5"}).dump() == R"({"fault":15,"meaning":"OC5"})");
  CHECK(json(run::event::Phase{"tare", 150, 2}).dump() == R"({"phase":"tare","rep":2,"setpoint_rpm":150.0})");
  CHECK(json(run::event::AmplifierIncident{"gap", 100, 75}).dump() ==
        R"({"at_sample":100,"lost_samples":75,"message":"gap"})");
  CHECK(json(run::event::DriveInhibited{false, true, "no ACK", "stopped by signal 2"}).dump() ==
        R"({"acknowledged":false,"broadcast":true,"problem":"no ACK","reason":"stopped by signal 2"})");

  const auto done =
      json::parse(json(run::event::PromptDone{"fill the cell", 3.012, true}).dump()).get<run::event::PromptDone>();
  CHECK(done.message == "fill the cell");
  CHECK(done.bed_height_mm == 3.012);
  CHECK(done.plate_lifted);
  // A payload missing a field reads with the field's default (a store of an older version).
  const auto partial = json::parse(R"({"setpoint_rpm":5})").get<run::event::SpeedEstimate>();
  CHECK(partial.setpoint_rpm == 5);
  CHECK(partial.estimate_rpm == 0);
}
