#include "plant/effect_registry.hpp"

#include <fmt/format.h>

#include <charconv>
#include <cmath>

#include "core/error.hpp"

namespace rheo::plant {

#define RHEO_EFFECT(id) EffectType id##_effect();
#include "plant/effects/effects.def"
#undef RHEO_EFFECT

namespace {

std::string known_ids() {
  std::string s;
  for (const auto& t : effect_types()) s += (s.empty() ? "" : ", ") + t.id;
  return s;
}

std::string range_text(const EffectParameter& p) {
  return fmt::format("{:g} to {:g}{}", p.min, p.max, p.unit.empty() ? "" : " " + p.unit);
}

std::string parameter_list(const EffectType& t) {
  std::string s;
  for (const auto& p : t.parameters) s += (s.empty() ? "" : ", ") + p.name + " (" + range_text(p) + ")";
  return s.empty() ? "no parameters" : s;
}

std::string trimmed(std::string s) {
  const auto b = s.find_first_not_of(" \t");
  const auto e = s.find_last_not_of(" \t");
  return b == std::string::npos ? std::string{} : s.substr(b, e - b + 1);
}

}  // namespace

const std::vector<EffectType>& effect_types() {
  static const std::vector<EffectType> types = {
#define RHEO_EFFECT(id) id##_effect(),
#include "plant/effects/effects.def"
#undef RHEO_EFFECT
  };
  return types;
}

const EffectType& effect_type(const std::string& id, const std::string& option) {
  for (const auto& t : effect_types())
    if (t.id == id) return t;
  throw InputError({option, 0, ""}, fmt::format("unknown effect id '{}'; the simulated rig knows {}", id, known_ids()));
}

EffectSpec parse_effect_spec(const std::string& text, const std::string& option) {
  const auto colon = text.find(':');
  EffectSpec spec;
  spec.id = trimmed(text.substr(0, colon));
  if (spec.id.empty()) throw InputError({option, 0, ""}, "expected ID[:name=value,...], got '" + text + "'");
  const EffectType& type = effect_type(spec.id, option);
  for (const auto& p : type.parameters) spec.values[p.name] = p.default_value;
  if (colon == std::string::npos) return spec;
  const std::string rest = text.substr(colon + 1);
  std::size_t start = 0;
  while (start <= rest.size()) {
    const auto comma = rest.find(',', start);
    const std::string item =
        trimmed(rest.substr(start, comma == std::string::npos ? std::string::npos : comma - start));
    start = comma == std::string::npos ? rest.size() + 1 : comma + 1;
    if (item.empty()) continue;
    const auto eq = item.find('=');
    if (eq == std::string::npos)
      throw InputError({option, 0, ""}, fmt::format("{}: expected name=value, got '{}'; {} takes {}", spec.id, item,
                                                    spec.id, parameter_list(type)));
    const std::string name = trimmed(item.substr(0, eq)), value_text = trimmed(item.substr(eq + 1));
    const EffectParameter* parameter = nullptr;
    for (const auto& p : type.parameters)
      if (p.name == name) parameter = &p;
    if (parameter == nullptr)
      throw InputError({option, 0, ""}, fmt::format("{}: unknown parameter '{}'; {} takes {}", spec.id, name, spec.id,
                                                    parameter_list(type)));
    double value = 0;
    const auto [end, ec] = std::from_chars(value_text.data(), value_text.data() + value_text.size(), value);
    if (ec != std::errc{} || end != value_text.data() + value_text.size() || !std::isfinite(value))
      throw InputError({option, 0, ""}, fmt::format("{}: {} must be a number ({}), got '{}'", spec.id, name,
                                                    range_text(*parameter), value_text));
    if (value < parameter->min || value > parameter->max)
      throw InputError({option, 0, ""}, fmt::format("{}: {} = {} is outside its physical range {}", spec.id, name,
                                                    value_text, range_text(*parameter)));
    spec.values[name] = value;
  }
  return spec;
}

EffectPtr make_effect(const EffectSpec& spec) {
  const EffectType& type = effect_type(spec.id);
  EffectValues values;
  for (const auto& p : type.parameters) {
    const auto it = spec.values.find(p.name);
    values[p.name] = it == spec.values.end() ? p.default_value : it->second;
  }
  return type.make(values);
}

std::string describe_effects() {
  std::string s;
  for (const auto& t : effect_types()) {
    s += fmt::format("{} ({}): {}\n", t.id, t.entry, t.summary);
    for (const auto& p : t.parameters)
      s += fmt::format("    {:<24} {:>10g}  [{}]  {}\n", p.name, p.default_value, range_text(p), p.meaning);
  }
  return s;
}

}  // namespace rheo::plant
