#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include "core/error.hpp"
#include "profile/rig_profile.hpp"

using namespace rheo;

namespace {
std::string read_file(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}
const std::filesystem::path kDefault = std::filesystem::path(RHEO_SOURCE_DIR) / "hw-profiles/opalinski-2016.toml";

// The default profile with one line replaced: the way a lab would mistype a file.
std::string with_line(const std::string& from, const std::string& to) {
  std::string text = read_file(kDefault);
  auto at = text.find(from);
  REQUIRE(at != std::string::npos);
  return text.replace(at, from.size(), to);
}

std::string error_of(const std::string& text) {
  try {
    profile::parse_profile(text, "bad.toml");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST_CASE("the default profile holds the rig of Opalinski et al. (2016)") {
  auto p = profile::load_profile(kDefault);
  CHECK(p.id == "opalinski-2016");
  CHECK(p.geometry.outer_radius_mm == 51.0);
  CHECK(p.geometry.inner_radius_mm == 44.0);
  CHECK(p.geometry.mean_diameter_mm == 95.0);
  CHECK(p.geometry.moment_arm_mm == 175.0);
  CHECK(p.geometry.plate_weight_N == 15.83);
  CHECK(p.normal_force.nominal_value == 200.0);
  CHECK(p.bed_height.unit == "mm");
  CHECK(p.drive.link.data_bits == 7);
  CHECK(p.sha256.size() == 64);
}

TEST_CASE("every bundled profile loads, and no two describe the same rig") {
  std::vector<profile::RigProfile> all;
  for (const auto& entry : std::filesystem::directory_iterator(std::filesystem::path(RHEO_SOURCE_DIR) / "hw-profiles"))
    if (entry.path().extension() == ".toml") all.push_back(profile::load_profile(entry.path()));
  REQUIRE(all.size() >= 2);
  for (std::size_t i = 0; i < all.size(); ++i)
    for (std::size_t j = i + 1; j < all.size(); ++j) CHECK(all[i].sha256 != all[j].sha256);
}

TEST_CASE("a profile error names the file, the line and the key") {
  CHECK(error_of(with_line("outer_radius_mm = 51.0", "outer_radius_mm = \"51\"")) ==
        "bad.toml:13: 'geometry.outer_radius_mm': expected a number");
  CHECK(error_of(with_line("plate_weight_N = 15.83", "plate_weight_N = -1.0")) ==
        "bad.toml:18: 'geometry.plate_weight_N': expected a number >= 0, got -1");
  CHECK_THAT(error_of(with_line("moment_arm_mm = 175.0\n", "")),
             Catch::Matches("bad.toml:\\d+: 'geometry.moment_arm_mm': missing key"));
  CHECK_THAT(error_of(with_line("parity = \"even\"", "parity = \"mark\"")),
             Catch::Contains("'amplifier.parity': expected \"none\", \"even\" or \"odd\", got \"mark\""));
  CHECK_THAT(
      error_of(with_line("amplifier_channel = 1", "amplifier_channel = 0")),
      Catch::Contains("'channels.tangential_force.amplifier_channel': channel 0 is already used by normal_force"));
  CHECK_THAT(error_of(with_line("address = 1", "address = 20")),
             Catch::Contains("'drive.address': expected a single LECOM address"));
  CHECK_THAT(error_of(with_line("inner_radius_mm = 44.0", "inner_radius_mm = 60.0")),
             Catch::Contains("'geometry.inner_radius_mm': expected inner_radius_mm < outer_radius_mm"));
  CHECK_THAT(error_of("[rig\nname = 1"), Catch::StartsWith("bad.toml:1: not valid TOML"));
}

TEST_CASE("a rig id resolves through the search path") {
  auto path = profile::find_profile("opalinski-2016");
  REQUIRE(path);
  CHECK(path->filename() == "opalinski-2016.toml");
  CHECK_FALSE(profile::find_profile("no-such-rig"));
  CHECK_FALSE(profile::find_profile("../etc/passwd"));
  CHECK_THROWS_AS(profile::resolve_profile("no-such-rig"), InputError);
}

TEST_CASE("amplifier assumptions can be overridden from the profile") {
  std::string text = read_file(kDefault);
  text += "\n[amplifier.assumptions]\nring_rows = 20000\nbdr_code_76800 = 1416\n";
  // A [amplifier.assumptions] header anywhere in the file is a sub-table of [amplifier].
  auto p = profile::parse_profile(text, "with-assumptions.toml");
  CHECK(p.amplifier.assumptions.at("ring_rows") == 20000);
  CHECK(p.amplifier.assumptions.at("bdr_code_76800") == 1416);
  CHECK_THROWS_WITH(
      profile::parse_profile(read_file(kDefault) + "\n[amplifier.assumptions]\nring_rows = \"many\"\n", "bad.toml"),
      Catch::Matchers::Contains("'amplifier.assumptions.ring_rows'"));
}

TEST_CASE("steady_state.drift_z is read when present, defaults to 4 when absent, and must not be negative") {
  CHECK(profile::parse_profile(read_file(kDefault), "p.toml").steady_state.drift_z == 4.0);
  // A profile written before the key keeps working, with the default.
  CHECK(profile::parse_profile(with_line("drift_z = 4.0\n", ""), "old.toml").steady_state.drift_z == 4.0);
  CHECK(profile::parse_profile(with_line("drift_z = 4.0", "drift_z = 2.5"), "p.toml").steady_state.drift_z == 2.5);
  CHECK_THAT(error_of(with_line("drift_z = 4.0", "drift_z = -1")),
             Catch::Matches("bad.toml:\\d+: 'steady_state.drift_z': expected a number >= 0, got -1"));
}
