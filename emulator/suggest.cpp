#include "emulator/suggest.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <random>
#include <sstream>
#include <stdexcept>

#include "core/version.hpp"

namespace rheo::emulator {

std::vector<SuggestedPoint> suggest_points(const Emulator& e, const SuggestOptions& options) {
  if (options.runs < 1) throw std::invalid_argument("runs: expected at least 1");
  const auto li = *e.input_index(log_inertial_number);
  const auto& irange = e.inputs()[li];
  // Candidates: random points of the free box; each scored by its mean predictive SD of τ/σ over
  // five values of log I across the training range. The least sure is taken, then the next least
  // sure farther than 0.15 of the box from every one taken (so that K runs do not crowd one corner).
  std::mt19937_64 rng(options.seed);
  std::uniform_real_distribution<double> unit(0, 1);
  struct Candidate {
    std::vector<double> u, raw;
    double score;
  };
  std::vector<Candidate> candidates;
  const auto d = e.inputs().size();
  for (int c = 0; c < 3000; ++c) {
    Candidate cand;
    cand.u.resize(d);
    cand.raw.resize(d);
    for (std::size_t k = 0; k < d; ++k) {
      cand.u[k] = unit(rng);
      cand.raw[k] = e.inputs()[k].low + cand.u[k] * (e.inputs()[k].high - e.inputs()[k].low);
    }
    double score = 0;
    for (int j = 0; j < 5; ++j) {
      auto x = cand.raw;
      x[li] = irange.low + (irange.high - irange.low) * j / 4.0;
      score += e.predict_ratio(x.data()).sd / 5;
    }
    cand.score = score;
    candidates.push_back(cand);
  }
  std::sort(candidates.begin(), candidates.end(),
            [](const Candidate& x, const Candidate& y) { return x.score > y.score; });
  std::vector<const Candidate*> chosen;
  for (const auto& c : candidates) {
    if (static_cast<int>(chosen.size()) == options.runs) break;
    bool far = true;
    for (const auto* o : chosen) {
      double d2 = 0;
      for (std::size_t k = 0; k < d; ++k)
        if (k != li) d2 += (c.u[k] - o->u[k]) * (c.u[k] - o->u[k]);
      far = far && d2 > 0.15 * 0.15;
    }
    if (far) chosen.push_back(&c);
  }
  std::vector<SuggestedPoint> points;
  for (const auto* c : chosen) points.push_back({c->raw, c->score});
  return points;
}

std::string suggested_design_toml(const Emulator& e, const std::string& emulator_label, const SuggestOptions& options,
                                  const std::vector<SuggestedPoint>& points) {
  const auto li = *e.input_index(log_inertial_number);
  const auto& prov = e.provenance;
  std::vector<double> rates = prov.value("rates_per_s", std::vector<double>{});
  std::sort(rates.rbegin(), rates.rend());
  std::vector<double> sigmas = prov.value("normal_stresses_Pa", std::vector<double>{});
  if (sigmas.empty() && e.normal_stress_Pa > 0) sigmas.push_back(e.normal_stress_Pa);
  std::vector<std::uint64_t> seeds = options.dem_seeds;
  if (seeds.empty()) seeds.push_back(1000 + options.seed);
  std::ostringstream toml;
  toml << fmt::format("# Suggested by rheo emulator suggest ({}): the {} parameter sets where {} is least sure\n",
                      software_version(), points.size(), emulator_label);
  toml << fmt::format(
      "# (mean predictive SD of tau/sigma over the training range of I). Run: rheo sweep --design "
      "THIS --material M --db F, then rebuild the emulator.\n");
  toml << "[sweep]\n";
  toml << fmt::format("name = \"{}\"\n",
                      options.name.empty() ? "refine " + prov.value("design", std::string("emulator")) : options.name);
  toml << "design = \"points\"\n";
  toml << fmt::format("dem_seeds = [{}]\n", fmt::join(seeds, ", "));
  toml << fmt::format("rates_per_s = [{}]\n", fmt::join(rates, ", "));
  toml << fmt::format("normal_stress_Pa = [{}]\n", fmt::join(sigmas, ", "));
  const auto dem = prov.value("dem", nlohmann::json::object());
  if (!dem.empty()) {
    toml << "\n[numerics]  # as the training runs\n";
    for (const auto& [k, v] : dem.items()) {
      if (k == "force")
        toml << fmt::format("{} = {}\n", k, v.get<bool>() ? "true" : "false");
      else
        toml << fmt::format("{} = {}\n", k, v.dump());
    }
  }
  for (const auto& p : points) {
    toml << "\n[[point]]\n";
    for (std::size_t k = 0; k < e.inputs().size(); ++k) {
      const auto& name = e.inputs()[k].name;
      if (k == li || name == "normal-stress-Pa") continue;
      toml << fmt::format("{} = {:.4f}\n", name, p.inputs[k]);
    }
    toml << fmt::format("# mean predictive SD of tau/sigma here: {:.4f}\n", p.ratio_sd);
  }
  return toml.str();
}

}  // namespace rheo::emulator
