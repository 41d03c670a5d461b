#include "report/diagnosis_figure.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <numeric>

namespace rheo::report {

namespace {
// gnuplot's enhanced text reads "_" as a subscript: effect ids are written with spaces.
std::string words(std::string id) {
  std::replace(id.begin(), id.end(), '_', ' ');
  return id;
}
std::string stem(const std::string& file) {
  // "log1.csv" → "log1"; a stored run, "lab.sqlite run 3", keeps its run number.
  const auto dot = file.rfind('.');
  if (dot == std::string::npos || file.find(' ', dot) != std::string::npos) return words(file);
  return words(file.substr(0, dot));
}
}  // namespace

Figure diagnosis_figure(const diagnose::Diagnosis& d, const std::vector<std::string>& log_names,
                        const DemOverlay* dem) {
  Figure f;
  const std::string named =
      d.effects.empty() ? "nothing named" : fmt::format("{}: {}", d.verdict, words(d.effects.front()));
  f.title = "Diagnosis (" + named + ")";
  Panel curve{"τ/σ against the simulation", "shear rate γ̇ (1/s)", "τ / σ_n (–)", true, {}};
  Panel residual{"residuals", d.axis_label, "measured − model, τ/σ (–)", false, {}};
  int logs = 0;
  for (int l : d.visit_log) logs = std::max(logs, l + 1);
  for (int log = 0; log < logs; ++log) {
    std::vector<std::size_t> idx;
    for (std::size_t i = 0; i < d.measured.size(); ++i)
      if (d.visit_log[i] == log) idx.push_back(i);
    std::sort(idx.begin(), idx.end(),
              [&](std::size_t a, std::size_t b) { return d.visit_gamma_dot_per_s[a] < d.visit_gamma_dot_per_s[b]; });
    const std::string name =
        log < static_cast<int>(log_names.size()) ? stem(log_names[log]) : fmt::format("log {}", log + 1);
    Series measured{name + " measured", {}, {}, {}, "points"};
    Series before{name + " simulation", {}, {}, {}, "lines"};
    Series after{
        name + " + " + (d.effects.empty() ? std::string("nothing") : words(d.effects.front())), {}, {}, {}, "lines"};
    Series r_before{name + " before", {}, {}, {}, "points"}, r_after{name + " after", {}, {}, {}, "points"};
    Series dem_before{name + " DEM re-run", {}, {}, {}, "lines"};
    Series dem_after{name + " DEM + " + (dem ? words(dem->part) : std::string()), {}, {}, {}, "lines"};
    for (std::size_t i : idx) {
      if (!d.visit_used.empty() && !d.visit_used[i]) continue;
      const double g = d.visit_gamma_dot_per_s[i];
      measured.x.push_back(g);
      measured.y.push_back(d.measured[i]);
      before.x.push_back(g);
      before.y.push_back(d.predicted_before[i]);
      after.x.push_back(g);
      after.y.push_back(d.predicted_after[i]);
      r_before.x.push_back(d.visit_axis[i]);
      r_before.y.push_back(d.measured[i] - d.predicted_before[i]);
      r_after.x.push_back(d.visit_axis[i]);
      r_after.y.push_back(d.measured[i] - d.predicted_after[i]);
      if (dem) {
        dem_before.x.push_back(g);
        dem_before.y.push_back(dem->before[i]);
        dem_after.x.push_back(g);
        dem_after.y.push_back(dem->after[i]);
      }
    }
    curve.series.push_back(std::move(measured));
    curve.series.push_back(std::move(before));
    if (!d.effects.empty()) curve.series.push_back(std::move(after));
    if (dem) {
      curve.series.push_back(std::move(dem_before));
      curve.series.push_back(std::move(dem_after));
    }
    residual.series.push_back(std::move(r_before));
    if (!d.effects.empty()) residual.series.push_back(std::move(r_after));
  }
  f.panels = {std::move(curve), std::move(residual)};
  f.panel_width_px = 640;
  return f;
}

}  // namespace rheo::report
