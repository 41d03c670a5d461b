#include "prove/score.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>

namespace rheo::prove {
namespace {

std::optional<double> parameter_value(const nlohmann::json& parameters, const std::string& name) {
  if (!parameters.is_object() || name.empty()) return std::nullopt;
  // Accept the bare name or "<effect>.<name>" / "<effect>/<name>" keys.
  for (auto it = parameters.begin(); it != parameters.end(); ++it) {
    const std::string& key = it.key();
    const bool match =
        key == name || (key.size() > name.size() && key.compare(key.size() - name.size(), name.size(), name) == 0 &&
                        (key[key.size() - name.size() - 1] == '.' || key[key.size() - name.size() - 1] == '/'));
    if (!match) continue;
    const auto& v = it.value();
    if (v.is_number()) return v.get<double>();
    if (v.is_object() && v.contains("value") && v["value"].is_number()) return v["value"].get<double>();
  }
  return std::nullopt;
}

}  // namespace

CaseScore score_case(const Truth& truth, const nlohmann::json& diagnosis) {
  CaseScore s;
  s.effect = truth.effect;
  s.size = truth.size;
  s.identifiable = truth.identifiable;
  s.detectable = truth.effect == "none" || truth.detectable;
  s.verdict = diagnosis.value("verdict", std::string{});
  if (diagnosis.contains("effects") && diagnosis["effects"].is_array())
    for (const auto& e : diagnosis["effects"])
      if (e.is_string()) s.effects.push_back(e.get<std::string>());
  if (s.verdict == "effect")
    s.named = s.effects.empty() ? "effect (unnamed)" : s.effects.front();
  else
    s.named = s.verdict.empty() ? "(no verdict)" : s.verdict;

  if (truth.effect == "none") {
    s.right = s.verdict == "none";
  } else if (s.verdict == "effect") {
    s.right = !s.effects.empty() && s.effects.front() == truth.effect;
  } else if (s.verdict == "unidentifiable") {
    s.right = !truth.identifiable && std::find(s.effects.begin(), s.effects.end(), truth.effect) != s.effects.end();
  }
  // Below the detection limit the data cannot tell, and saying so is right.
  if (!s.detectable && s.verdict == "none") s.right = true;
  s.signal_ratio = truth.signal_ratio;
  for (const auto& e : truth.expected) {
    if (e.verdict != s.verdict) continue;
    if (e.verdict == "none")
      s.acceptable = true;
    else if (e.verdict == "effect")
      s.acceptable = !s.effects.empty() && s.effects.front() == e.effect;
    else
      s.acceptable = std::find(s.effects.begin(), s.effects.end(), e.effect) != s.effects.end();
    if (s.acceptable) break;
  }
  if (truth.expected.empty()) s.acceptable = s.right;
  if (truth.effect != "none" && s.verdict == "effect" && s.right && diagnosis.contains("parameters")) {
    s.estimate = parameter_value(diagnosis["parameters"], truth.size_parameter);
    // The truth's own value of the parameter where it states one (signed: a drift runs up or
    // down), else the size.
    const auto stated = truth.parameters.find(truth.size_parameter);
    const double truth_value = stated != truth.parameters.end() ? stated->second : truth.size;
    if (s.estimate && truth_value != 0) s.relative_error = std::abs(*s.estimate - truth_value) / std::abs(truth_value);
  }
  return s;
}

nlohmann::json score(const std::vector<Truth>& truths, const std::vector<nlohmann::json>& diagnoses) {
  if (truths.size() != diagnoses.size())
    throw std::invalid_argument("score: " + std::to_string(truths.size()) + " truths but " +
                                std::to_string(diagnoses.size()) + " diagnoses");
  nlohmann::json cases = nlohmann::json::array();
  std::map<std::string, std::map<std::string, int>> confusion;
  struct Tally {
    int cases = 0, right = 0;
    int bin_cases[3] = {0, 0, 0}, bin_right[3] = {0, 0, 0};
    std::vector<double> rel_errors;
  };
  std::map<std::string, Tally> per_effect;
  int right = 0, acceptable = 0, nulls = 0, null_none = 0;
  for (std::size_t k = 0; k < truths.size(); ++k) {
    const CaseScore s = score_case(truths[k], diagnoses[k]);
    right += s.right;
    acceptable += s.acceptable;
    confusion[s.effect][s.named] += 1;
    if (s.effect == "none") {
      ++nulls;
      null_none += s.verdict == "none";
    } else {
      Tally& t = per_effect[s.effect];
      ++t.cases;
      t.right += s.right;
      // Tercile of the size in the log of the effect's drawn range (bigger or smaller = stronger
      // depends on the effect: the bins are labelled with their size range).
      int bin = 1;
      try {
        const auto& info = effect_info(s.effect);
        const double u =
            (std::log(s.size) - std::log(info.size_min)) / (std::log(info.size_max) - std::log(info.size_min));
        bin = std::clamp(static_cast<int>(u * 3), 0, 2);
      } catch (const std::invalid_argument&) {
      }
      ++t.bin_cases[bin];
      t.bin_right[bin] += s.right;
      if (s.relative_error) t.rel_errors.push_back(*s.relative_error);
    }
    nlohmann::json c = {{"effect", s.effect},
                        {"size", s.size},
                        {"identifiable", s.identifiable},
                        {"detectable", s.detectable},
                        {"verdict", s.verdict},
                        {"effects", s.effects},
                        {"named", s.named},
                        {"right", s.right},
                        {"acceptable", s.acceptable},
                        {"signal_ratio", s.signal_ratio},
                        {"design", truths[k].design}};
    c["estimate"] = s.estimate ? nlohmann::json(*s.estimate) : nlohmann::json(nullptr);
    c["relative_error"] = s.relative_error ? nlohmann::json(*s.relative_error) : nlohmann::json(nullptr);
    cases.push_back(c);
  }
  nlohmann::json effects = nlohmann::json::object();
  for (const auto& [id, t] : per_effect) {
    nlohmann::json bins = nlohmann::json::array();
    double lo = 0, hi = 0;
    try {
      lo = effect_info(id).size_min;
      hi = effect_info(id).size_max;
    } catch (const std::invalid_argument&) {
    }
    for (int b = 0; b < 3; ++b) {
      nlohmann::json bin = {{"cases", t.bin_cases[b]}, {"right", t.bin_right[b]}};
      if (lo > 0 && hi > 0) {
        bin["size_from"] = std::exp(std::log(lo) + (std::log(hi) - std::log(lo)) * b / 3.0);
        bin["size_to"] = std::exp(std::log(lo) + (std::log(hi) - std::log(lo)) * (b + 1) / 3.0);
      }
      bin["detection_rate"] =
          t.bin_cases[b] ? nlohmann::json(double(t.bin_right[b]) / t.bin_cases[b]) : nlohmann::json(nullptr);
      bins.push_back(bin);
    }
    nlohmann::json e = {
        {"cases", t.cases}, {"right", t.right}, {"detection_rate", double(t.right) / t.cases}, {"by_size", bins}};
    if (!t.rel_errors.empty()) {
      std::vector<double> sorted = t.rel_errors;
      std::sort(sorted.begin(), sorted.end());
      e["parameter_relative_error_median"] = sorted[sorted.size() / 2];
      e["parameter_estimates"] = sorted.size();
    } else {
      e["parameter_relative_error_median"] = nullptr;
      e["parameter_estimates"] = 0;
    }
    effects[id] = e;
  }
  nlohmann::json out;
  out["format"] = "rheo-prove-score/1";
  out["case_count"] = truths.size();
  out["right"] = right;
  out["accuracy"] =
      truths.empty() ? nlohmann::json(nullptr) : nlohmann::json(double(right) / static_cast<double>(truths.size()));
  out["acceptable_rate"] = truths.empty() ? nlohmann::json(nullptr)
                                          : nlohmann::json(double(acceptable) / static_cast<double>(truths.size()));
  out["null_cases"] = nulls;
  out["null_none_rate"] = nulls ? nlohmann::json(double(null_none) / nulls) : nlohmann::json(nullptr);
  out["confusion"] = confusion;
  out["per_effect"] = effects;
  out["cases"] = cases;
  return out;
}

nlohmann::json score_cases(const std::vector<Case>& cases, const DiagnoseCase& diagnose_case) {
  std::vector<Truth> truths;
  std::vector<nlohmann::json> diagnoses;
  for (const auto& c : cases) {
    truths.push_back(c.truth);
    diagnoses.push_back(diagnose_case(c));
  }
  return score(truths, diagnoses);
}

}  // namespace rheo::prove
