#include "run/plan.hpp"

#include <fmt/format.h>
#include <toml++/toml.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "core/error.hpp"

namespace rheo::run {
namespace {

// Typed access to one table of the plan; every error names the file, the line and the key.
class Keys {
 public:
  Keys(const toml::table& t, std::string file, std::string prefix)
      : t_(t), file_(std::move(file)), prefix_(std::move(prefix)) {}
  [[noreturn]] void fail(std::string_view key, const std::string& problem) const {
    const toml::node* n = t_.get(key);
    throw InputError({file_, n ? n->source().begin.line : t_.source().begin.line, prefix_ + std::string(key)}, problem);
  }
  bool has(std::string_view key) const { return t_.get(key) != nullptr; }
  Keys table(std::string_view key) const {
    const toml::node* n = t_.get(key);
    if (!n) fail(key, "missing table [" + prefix_ + std::string(key) + "]");
    if (!n->is_table()) fail(key, "expected a table");
    return Keys(*n->as_table(), file_, prefix_ + std::string(key) + ".");
  }
  double number(std::string_view key) const {
    const toml::node* n = t_.get(key);
    if (!n) fail(key, "missing key");
    if (auto v = n->value_exact<double>()) {
      if (!std::isfinite(*v)) fail(key, "expected a finite number");
      return *v;
    }
    if (auto v = n->value_exact<int64_t>()) return static_cast<double>(*v);
    fail(key, "expected a number");
  }
  double positive(std::string_view key) const {
    const double v = number(key);
    if (!(v > 0)) fail(key, fmt::format("expected a positive number, got {:g}", v));
    return v;
  }
  double non_negative_or(std::string_view key, double fallback) const {
    if (!has(key)) return fallback;
    const double v = number(key);
    if (v < 0) fail(key, fmt::format("expected a number >= 0, got {:g}", v));
    return v;
  }
  std::string text_or(std::string_view key, std::string fallback) const {
    const toml::node* n = t_.get(key);
    if (!n) return fallback;
    auto v = n->value_exact<std::string>();
    if (!v) fail(key, "expected a string");
    return *v;
  }
  bool boolean_or(std::string_view key, bool fallback) const {
    const toml::node* n = t_.get(key);
    if (!n) return fallback;
    auto v = n->value_exact<bool>();
    if (!v) fail(key, "expected true or false");
    return *v;
  }
  std::vector<double> numbers(std::string_view key) const {
    const toml::node* n = t_.get(key);
    if (!n) fail(key, "missing key");
    const toml::array* a = n->as_array();
    if (!a || a->empty()) fail(key, "expected a non-empty array of numbers");
    std::vector<double> out;
    for (const auto& e : *a) {
      if (auto d = e.value_exact<double>())
        out.push_back(*d);
      else if (auto i = e.value_exact<int64_t>())
        out.push_back(static_cast<double>(*i));
      else
        fail(key, "expected a non-empty array of numbers");
      if (!(out.back() > 0)) fail(key, fmt::format("expected positive speeds, got {:g}", out.back()));
    }
    return out;
  }

 private:
  const toml::table& t_;
  std::string file_;
  std::string prefix_;
};

// Every key a plan may hold, per table: a misspelt key is an error, not a default taken silently.
void refuse_unknown_keys(const toml::table& root, const std::string& file) {
  static const std::map<std::string, std::set<std::string>> known = {
      {"plan", {"name", "material", "moisture_pct", "operator"}},
      {"bed", {"height_mm", "tolerance_mm"}},
      {"speeds", {"rpm", "order", "ramp_timeout_s", "min_dwell_s", "max_dwell_s", "record_s", "if_unsteady"}},
      {"tare", {"mode", "record_s"}},
      {"repetitions", {"count", "pause_s"}},
      {"faults", {"amplifier_link_lost"}},
  };
  auto list = [](const auto& names) {
    std::string out;
    for (const auto& n : names) out += (out.empty() ? "" : ", ") + std::string(n);
    return out;
  };
  for (const auto& [table_key, node] : root) {
    const std::string table(table_key.str());
    const auto it = known.find(table);
    if (it == known.end()) {
      std::vector<std::string> tables;
      for (const auto& [name, keys] : known) tables.push_back("[" + name + "]");
      throw InputError({file, node.source().begin.line, table}, "unknown table; a plan has " + list(tables));
    }
    if (!node.is_table()) continue;  // the table reader says what was expected
    for (const auto& [key, value] : *node.as_table()) {
      if (it->second.contains(std::string(key.str()))) continue;
      throw InputError({file, value.source().begin.line, table + "." + std::string(key.str())},
                       "unknown key; [" + table + "] has " + list(it->second));
    }
  }
}

}  // namespace

Plan parse_plan(std::string_view toml_text, const std::string& source_name) {
  toml::table root;
  try {
    root = toml::parse(toml_text, source_name);
  } catch (const toml::parse_error& e) {
    throw InputError({source_name, e.source().begin.line, ""}, "not valid TOML: " + std::string(e.description()));
  }
  refuse_unknown_keys(root, source_name);
  Keys top(root, source_name, "");
  Plan p;
  p.source_path = source_name;
  p.toml_text = std::string(toml_text);

  Keys plan = top.table("plan");
  p.name = plan.text_or("name", "");
  p.material = plan.text_or("material", "");
  if (plan.has("moisture_pct")) p.moisture_pct = plan.number("moisture_pct");
  p.operator_name = plan.text_or("operator", "");

  Keys bed = top.table("bed");
  p.bed_height_mm = bed.positive("height_mm");
  p.bed_tolerance_mm = bed.has("tolerance_mm") ? bed.positive("tolerance_mm") : 0.1;

  Keys speeds = top.table("speeds");
  p.speeds_rpm = speeds.numbers("rpm");
  const std::string order = speeds.text_or("order", "up");
  if (order == "up")
    p.order = SpeedOrder::up;
  else if (order == "down")
    p.order = SpeedOrder::down;
  else if (order == "up-down")
    p.order = SpeedOrder::up_down;
  else
    speeds.fail("order", "expected \"up\", \"down\" or \"up-down\", got \"" + order + "\"");
  p.ramp_timeout_s = speeds.has("ramp_timeout_s") ? speeds.positive("ramp_timeout_s") : 30.0;
  if (speeds.has("min_dwell_s")) p.min_dwell_s = speeds.non_negative_or("min_dwell_s", 0);
  if (speeds.has("max_dwell_s")) p.max_dwell_s = speeds.positive("max_dwell_s");
  p.record_s = speeds.positive("record_s");
  const std::string unsteady = speeds.text_or("if_unsteady", "continue");
  if (unsteady != "continue" && unsteady != "stop")
    speeds.fail("if_unsteady", "expected \"continue\" or \"stop\", got \"" + unsteady + "\"");
  p.stop_if_unsteady = unsteady == "stop";

  Keys tare = top.table("tare");
  const std::string mode = tare.text_or("mode", "prompt");
  if (mode == "prompt")
    p.tare = TareMode::prompt;
  else if (mode == "automatic")
    p.tare = TareMode::automatic;
  else if (mode == "none")
    p.tare = TareMode::none;
  else
    tare.fail("mode", "expected \"prompt\", \"automatic\" or \"none\", got \"" + mode + "\"");
  if (p.tare != TareMode::none) p.tare_record_s = tare.positive("record_s");

  Keys reps = top.table("repetitions");
  const double count = reps.positive("count");
  if (count != std::floor(count) || count > 100)
    reps.fail("count", fmt::format("expected a whole number from 1 to 100, got {:g}", count));
  p.repetitions = static_cast<int>(count);
  p.pause_between_repetitions_s = reps.non_negative_or("pause_s", 0);

  if (top.has("faults")) {
    Keys faults = top.table("faults");
    const std::string link = faults.text_or("amplifier_link_lost", "continue");
    if (link != "continue" && link != "stop")
      faults.fail("amplifier_link_lost", "expected \"continue\" or \"stop\", got \"" + link + "\"");
    p.stop_on_amplifier_link_loss = link == "stop";
  }
  if (p.min_dwell_s && p.max_dwell_s && *p.max_dwell_s < *p.min_dwell_s)
    speeds.fail("max_dwell_s", "expected max_dwell_s >= min_dwell_s");
  return p;
}

Plan load_plan(const std::string& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError({file, 0, ""}, "cannot open test plan");
  std::ostringstream text;
  text << in.rdbuf();
  return parse_plan(text.str(), file);
}

double effective_min_dwell_s(const Plan& plan, const profile::RigProfile& rig) {
  return plan.min_dwell_s.value_or(rig.steady_state.min_dwell_s);
}
double effective_max_dwell_s(const Plan& plan, const profile::RigProfile& rig) {
  return plan.max_dwell_s.value_or(rig.steady_state.max_dwell_s);
}

std::vector<std::string> check_plan(const Plan& plan, const profile::RigProfile& rig) {
  std::vector<std::string> problems;
  const auto where = [&](const char* key) { return fmt::format("{}: '{}'", plan.source_path, key); };
  for (double rpm : plan.speeds_rpm)
    if (rpm < rig.speed.min_rpm || rpm > rig.speed.max_rpm)
      problems.push_back(fmt::format("{}: {:g} rpm is outside the rig's {:g}-{:g} rpm", where("speeds.rpm"), rpm,
                                     rig.speed.min_rpm, rig.speed.max_rpm));
  const double max_cell_rpm = 60.0 * rig.drive.max_frequency_hz / (rig.drive.motor_pole_pairs * rig.drive.gear_ratio);
  for (double rpm : plan.speeds_rpm)
    if (rpm > max_cell_rpm)
      problems.push_back(
          fmt::format("{}: {:g} rpm needs more than the drive's {:g} Hz (at most {:.0f} rpm at the cell)",
                      where("speeds.rpm"), rpm, rig.drive.max_frequency_hz, max_cell_rpm));
  if (plan.bed_height_mm + plan.bed_tolerance_mm > rig.bed_height.nominal_value)
    problems.push_back(fmt::format("{}: {:g} mm is beyond the bed-height transducer's {:g} mm", where("bed.height_mm"),
                                   plan.bed_height_mm, rig.bed_height.nominal_value));
  if (plan.record_s < rig.steady_state.window_s)
    problems.push_back(fmt::format("{}: {:g} s is shorter than the rig's steady-state window of {:g} s",
                                   where("speeds.record_s"), plan.record_s, rig.steady_state.window_s));
  if (plan.tare != TareMode::none && plan.tare_record_s < rig.steady_state.window_s)
    problems.push_back(fmt::format("{}: {:g} s is shorter than the rig's steady-state window of {:g} s",
                                   where("tare.record_s"), plan.tare_record_s, rig.steady_state.window_s));
  if (effective_max_dwell_s(plan, rig) < effective_min_dwell_s(plan, rig))
    problems.push_back(fmt::format("{}: the longest dwell ({:g} s) is shorter than the shortest ({:g} s)",
                                   where("speeds.max_dwell_s"), effective_max_dwell_s(plan, rig),
                                   effective_min_dwell_s(plan, rig)));
  if (plan.tare == TareMode::none)
    problems.push_back(
        fmt::format("{}: no tare: Eqs. 1-3 need the seal friction f_n, f_t; the reduction will refuse this run",
                    where("tare.mode")));
  return problems;
}

std::vector<Step> expand_plan(const Plan& plan) {
  std::vector<double> order = plan.speeds_rpm;
  std::sort(order.begin(), order.end());
  if (plan.order == SpeedOrder::down) std::reverse(order.begin(), order.end());
  if (plan.order == SpeedOrder::up_down) {
    const std::vector<double> up = order;
    order.insert(order.end(), up.rbegin() + 1, up.rend());
  }

  std::vector<Step> steps;
  for (int rep = 1; rep <= plan.repetitions; ++rep) {
    Step bed{
        StepKind::prompt,
        "",
        0,
        rep,
        fmt::format("Repetition {} of {}: fill the cell, set the bed height to {:.2f} ± {:.2f} mm and lower the plate",
                    rep, plan.repetitions, plan.bed_height_mm, plan.bed_tolerance_mm),
        true,
        false,
        0};
    steps.push_back(bed);
    for (double rpm : order) steps.push_back({StepKind::dwell, "work", rpm, rep, "", false, false, 0});
    if (plan.tare != TareMode::none) {
      steps.push_back({StepKind::prompt, "", 0, rep,
                       plan.tare == TareMode::automatic
                           ? "Lifting the plate (positioner) for the tare"
                           : "Lift the plate clear of the bed for the tare (seal friction only)",
                       false, true, 0});
      for (double rpm : order) steps.push_back({StepKind::dwell, "tare", rpm, rep, "", false, true, 0});
    }
    if (rep < plan.repetitions && plan.pause_between_repetitions_s > 0)
      steps.push_back(
          {StepKind::pause, "", 0, rep, "pause between repetitions", false, true, plan.pause_between_repetitions_s});
  }
  return steps;
}

}  // namespace rheo::run
