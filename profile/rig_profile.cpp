#include "profile/rig_profile.hpp"

#include <toml++/toml.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "core/error.hpp"
#include "core/sha256.hpp"

namespace rheo::profile {
namespace {

// Reads typed values out of one TOML table and names the file and the full key in every error.
class TableReader {
 public:
  TableReader(const toml::table& table, std::string file, std::string prefix)
      : table_(table), file_(std::move(file)), prefix_(std::move(prefix)) {}

  [[noreturn]] void fail(std::string_view key, const std::string& problem) const {
    throw InputError({file_, line_of(key), prefix_ + std::string(key)}, problem);
  }

  TableReader table(std::string_view key) const {
    const toml::node* node = table_.get(key);
    if (node == nullptr) fail(key, "missing table; expected [" + prefix_ + std::string(key) + "]");
    if (!node->is_table()) fail(key, "expected a table");
    return TableReader(*node->as_table(), file_, prefix_ + std::string(key) + ".");
  }

  double number(std::string_view key) const {
    const toml::node* node = require(key);
    if (auto v = node->value_exact<double>()) return check_finite(key, *v);
    if (auto v = node->value_exact<int64_t>()) return static_cast<double>(*v);
    fail(key, "expected a number");
  }
  double number_or(std::string_view key, double fallback) const { return table_.get(key) ? number(key) : fallback; }
  double positive(std::string_view key) const {
    double v = number(key);
    if (!(v > 0)) fail(key, "expected a positive number, got " + format(v));
    return v;
  }
  double non_negative(std::string_view key) const {
    double v = number(key);
    if (v < 0) fail(key, "expected a number >= 0, got " + format(v));
    return v;
  }
  long integer(std::string_view key, long lo, long hi) const {
    const toml::node* node = require(key);
    auto v = node->value_exact<int64_t>();
    if (!v) fail(key, "expected an integer");
    if (*v < lo || *v > hi)
      fail(key, "expected an integer from " + std::to_string(lo) + " to " + std::to_string(hi) + ", got " +
                    std::to_string(*v));
    return static_cast<long>(*v);
  }
  std::string text(std::string_view key) const {
    const toml::node* node = require(key);
    auto v = node->value_exact<std::string>();
    if (!v) fail(key, "expected a string");
    return *v;
  }
  std::string text_or(std::string_view key, std::string fallback) const {
    return table_.get(key) ? text(key) : fallback;
  }
  bool boolean_or(std::string_view key, bool fallback) const {
    const toml::node* node = table_.get(key);
    if (!node) return fallback;
    auto v = node->value_exact<bool>();
    if (!v) fail(key, "expected true or false");
    return *v;
  }
  bool has(std::string_view key) const { return table_.get(key) != nullptr; }
  const toml::table& raw() const { return table_; }
  const std::string& file() const { return file_; }
  const std::string& prefix() const { return prefix_; }

 private:
  const toml::node* require(std::string_view key) const {
    const toml::node* node = table_.get(key);
    if (node == nullptr) fail(key, "missing key");
    return node;
  }
  double check_finite(std::string_view key, double v) const {
    if (!std::isfinite(v)) fail(key, "expected a finite number");
    return v;
  }
  std::size_t line_of(std::string_view key) const {
    if (const toml::node* node = table_.get(key)) return node->source().begin.line;
    return table_.source().begin.line;
  }
  static std::string format(double v) {
    std::ostringstream s;
    s << v;
    return s.str();
  }

  const toml::table& table_;
  std::string file_;
  std::string prefix_;
};

Parity parse_parity(const TableReader& t, std::string_view key) {
  std::string v = t.text(key);
  if (v == "none") return Parity::none;
  if (v == "even") return Parity::even;
  if (v == "odd") return Parity::odd;
  t.fail(key, "expected \"none\", \"even\" or \"odd\", got \"" + v + "\"");
}

Bridge parse_bridge(const TableReader& t, std::string_view key) {
  std::string v = t.text(key);
  if (v == "full") return Bridge::full;
  if (v == "half") return Bridge::half;
  if (v == "quarter") return Bridge::quarter;
  t.fail(key, "expected \"full\", \"half\" or \"quarter\", got \"" + v + "\"");
}

SerialLink parse_link(const TableReader& t) {
  SerialLink link;
  link.port = t.text("port");
  link.baud = static_cast<unsigned>(t.integer("baud", 300, 1'000'000));
  link.data_bits = static_cast<unsigned>(t.integer("data_bits", 7, 8));
  link.parity = parse_parity(t, "parity");
  link.stop_bits = static_cast<unsigned>(t.integer("stop_bits", 1, 2));
  return link;
}

Channel parse_channel(const TableReader& channels, std::string_view role, std::string_view unit) {
  TableReader t = channels.table(role);
  Channel c;
  c.role = std::string(role);
  c.transducer = t.text("transducer");
  c.amplifier_channel = static_cast<int>(t.integer("amplifier_channel", 0, 79));
  c.bridge = parse_bridge(t, "bridge");
  c.range_mV_per_V = t.positive("range_mV_per_V");
  c.nominal_value = t.positive("nominal_value");
  c.unit = t.text("unit");
  if (c.unit != unit)
    t.fail("unit", "expected \"" + std::string(unit) + "\" for " + std::string(role) + ", got \"" + c.unit + "\"");
  c.sensitivity_mV_per_V = t.positive("sensitivity_mV_per_V");
  c.zero_mV_per_V = t.number_or("zero_mV_per_V", 0.0);
  c.accuracy_class_pct = t.number_or("accuracy_class_pct", 0.0);
  if (c.sensitivity_mV_per_V > c.range_mV_per_V * 26000.0 / 25000.0)
    t.fail("range_mV_per_V", "the range (" + std::to_string(c.range_mV_per_V) +
                                 " mV/V) is below the transducer's full-scale output (" +
                                 std::to_string(c.sensitivity_mV_per_V) + " mV/V)");
  return c;
}

}  // namespace

const Channel& RigProfile::channel(std::string_view role) const {
  if (role == "normal_force") return normal_force;
  if (role == "tangential_force") return tangential_force;
  if (role == "bed_height") return bed_height;
  throw std::invalid_argument("no channel role '" + std::string(role) + "' in a rig profile");
}

RigProfile parse_profile(std::string_view toml_text, const std::string& source_name) {
  toml::table root;
  try {
    root = toml::parse(toml_text, source_name);
  } catch (const toml::parse_error& e) {
    throw InputError({source_name, e.source().begin.line, ""},
                     std::string("not valid TOML: ") + std::string(e.description()));
  }
  TableReader top(root, source_name, "");
  RigProfile p;
  p.source_path = source_name;
  p.toml_text = std::string(toml_text);
  p.sha256 = sha256_hex(toml_text);
  p.id = std::filesystem::path(source_name).stem().string();

  TableReader rig = top.table("rig");
  p.name = rig.text("name");
  p.reference = rig.text_or("reference", "");
  p.hypothetical = rig.boolean_or("hypothetical", false);

  TableReader g = top.table("geometry");
  p.geometry.outer_radius_mm = g.positive("outer_radius_mm");
  p.geometry.inner_radius_mm = g.positive("inner_radius_mm");
  p.geometry.mean_diameter_mm = g.positive("mean_diameter_mm");
  p.geometry.annulus_depth_mm = g.positive("annulus_depth_mm");
  p.geometry.moment_arm_mm = g.positive("moment_arm_mm");
  p.geometry.plate_weight_N = g.non_negative("plate_weight_N");
  if (p.geometry.inner_radius_mm >= p.geometry.outer_radius_mm)
    g.fail("inner_radius_mm",
           "expected inner_radius_mm < outer_radius_mm (" + std::to_string(p.geometry.outer_radius_mm) + ")");
  const double d = p.geometry.mean_diameter_mm;
  if (d < 2 * p.geometry.inner_radius_mm || d > 2 * p.geometry.outer_radius_mm)
    g.fail("mean_diameter_mm", "expected a diameter between 2*inner_radius_mm and 2*outer_radius_mm");

  TableReader a = top.table("amplifier");
  p.amplifier.model = a.text("model");
  p.amplifier.link = parse_link(a);
  p.amplifier.operating_baud = static_cast<unsigned>(a.integer("operating_baud", 300, 1'000'000));
  p.amplifier.sample_rate_hz = a.positive("sample_rate_hz");
  p.amplifier.filter = a.text("filter");
  if (p.amplifier.filter != "mean" && p.amplifier.filter != "butterworth" && p.amplifier.filter != "bessel")
    a.fail("filter", "expected \"mean\", \"butterworth\" or \"bessel\", got \"" + p.amplifier.filter + "\"");
  p.amplifier.filter_cutoff_hz = a.positive("filter_cutoff_hz");
  if (a.has("assumptions")) {
    TableReader assumptions = a.table("assumptions");
    for (const auto& [key, node] : assumptions.raw())
      p.amplifier.assumptions[std::string(key.str())] = assumptions.number(key.str());
  }

  TableReader ch = top.table("channels");
  p.normal_force = parse_channel(ch, "normal_force", "N");
  p.tangential_force = parse_channel(ch, "tangential_force", "N");
  p.bed_height = parse_channel(ch, "bed_height", "mm");
  const Channel* all[] = {&p.normal_force, &p.tangential_force, &p.bed_height};
  for (int i = 0; i < 3; ++i)
    for (int j = i + 1; j < 3; ++j)
      if (all[i]->amplifier_channel == all[j]->amplifier_channel)
        ch.table(all[j]->role)
            .fail("amplifier_channel",
                  "channel " + std::to_string(all[j]->amplifier_channel) + " is already used by " + all[i]->role);

  TableReader dr = top.table("drive");
  p.drive.model = dr.text("model");
  p.drive.link = parse_link(dr);
  p.drive.address = static_cast<int>(dr.integer("address", 1, 99));
  if (p.drive.address % 10 == 0)
    dr.fail("address", "expected a single LECOM address (01-99, not a multiple of 10: those are group addresses)");
  p.drive.motor_pole_pairs = static_cast<int>(dr.integer("motor_pole_pairs", 1, 12));
  p.drive.rated_slip_rpm = dr.non_negative("rated_slip_rpm");
  p.drive.rated_torque_Nm = dr.positive("rated_torque_Nm");
  p.drive.gear_ratio = dr.positive("gear_ratio");
  p.drive.max_frequency_hz = dr.positive("max_frequency_hz");
  p.drive.accel_time_s = dr.non_negative("accel_time_s");
  p.drive.decel_time_s = dr.non_negative("decel_time_s");
  p.drive.slip_compensation = dr.boolean_or("slip_compensation", false);
  p.drive.comm_timeout_ms = dr.positive("comm_timeout_ms");
  p.drive.retries = static_cast<unsigned>(dr.integer("retries", 0, 10));
  p.drive.watchdog_s = dr.number_or("watchdog_s", 0.0);
  if (dr.has("codes")) {
    TableReader codes = dr.table("codes");
    for (const auto& [key, node] : codes.raw()) {
      auto v = node.value_exact<int64_t>();
      if (!v || *v < 0 || *v > 65535) codes.fail(key.str(), "expected a LECOM code number 0-65535");
      p.drive.codes[std::string(key.str())] = static_cast<int>(*v);
    }
  }

  TableReader sp = top.table("speed");
  p.speed.resolution_rpm = sp.positive("resolution_rpm");
  p.speed.min_rpm = sp.positive("min_rpm");
  p.speed.max_rpm = sp.positive("max_rpm");
  if (p.speed.min_rpm >= p.speed.max_rpm) sp.fail("min_rpm", "expected min_rpm < max_rpm");

  TableReader ss = top.table("steady_state");
  p.steady_state.window_s = ss.positive("window_s");
  p.steady_state.max_drift_N = ss.positive("max_drift_N");
  p.steady_state.max_drift_rel = ss.non_negative("max_drift_rel");
  if (ss.has("drift_z"))
    p.steady_state.drift_z = ss.non_negative("drift_z");  // optional: profiles before it keep working
  p.steady_state.max_sd_N = ss.positive("max_sd_N");
  p.steady_state.max_sd_rel = ss.non_negative("max_sd_rel");
  p.steady_state.min_dwell_s = ss.non_negative("min_dwell_s");
  p.steady_state.max_dwell_s = ss.positive("max_dwell_s");
  if (p.steady_state.max_dwell_s <= p.steady_state.window_s) ss.fail("max_dwell_s", "expected max_dwell_s > window_s");
  return p;
}

RigProfile load_profile(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError({file.string(), 0, ""}, "cannot open rig profile");
  std::ostringstream text;
  text << in.rdbuf();
  return parse_profile(text.str(), file.string());
}

std::vector<std::filesystem::path> profile_search_path() {
  std::vector<std::filesystem::path> dirs;
  if (const char* env = std::getenv("RHEO_PROFILE_PATH")) {
    std::string_view rest(env);
    while (!rest.empty()) {
      auto colon = rest.find(':');
      auto part = rest.substr(0, colon);
      if (!part.empty()) dirs.emplace_back(std::string(part));
      if (colon == std::string_view::npos) break;
      rest.remove_prefix(colon + 1);
    }
  }
  dirs.emplace_back(RHEO_SOURCE_PROFILE_DIR);
  dirs.emplace_back(RHEO_INSTALLED_PROFILE_DIR);
  return dirs;
}

std::optional<std::filesystem::path> find_profile(std::string_view rig_id) {
  if (rig_id.empty() || rig_id.find('/') != std::string_view::npos) return std::nullopt;
  for (const auto& dir : profile_search_path()) {
    auto candidate = dir / (std::string(rig_id) + ".toml");
    if (std::filesystem::is_regular_file(candidate)) return candidate;
  }
  return std::nullopt;
}

RigProfile resolve_profile(const std::string& file_or_id) {
  if (std::filesystem::is_regular_file(file_or_id)) return load_profile(file_or_id);
  if (auto found = find_profile(file_or_id)) return load_profile(*found);
  std::string searched;
  for (const auto& dir : profile_search_path()) searched += " " + dir.string();
  throw InputError({file_or_id, 0, ""}, "no such rig profile file, and no rig id of that name in:" + searched);
}

std::string_view to_string(Parity parity) {
  switch (parity) {
    case Parity::none:
      return "none";
    case Parity::even:
      return "even";
    case Parity::odd:
      return "odd";
  }
  return "?";
}

std::string_view to_string(Bridge bridge) {
  switch (bridge) {
    case Bridge::full:
      return "full";
    case Bridge::half:
      return "half";
    case Bridge::quarter:
      return "quarter";
  }
  return "?";
}

}  // namespace rheo::profile
