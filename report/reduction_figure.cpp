#include "report/reduction_figure.hpp"

#include <fmt/format.h>

#include <filesystem>

namespace rheo::report {

Figure reduction_figure(const reduction::Reduction& reduction) {
  Figure f;
  std::string material;
  for (const auto& log : reduction.logs)
    if (!log.material.empty()) material = log.material;
  f.title = material.empty() ? "Annular shear cell: reduced points" : "Annular shear cell: " + material;
  Panel tau{"shear stress", "shear rate γ̇ (1/s)", "τ (Pa)", false, {}};
  Panel sigma{"normal stress", "shear rate γ̇ (1/s)", "σ_n (Pa)", false, {}};
  Panel ratio{"stress ratio", "shear rate γ̇ (1/s)", "τ / σ_n (–)", false, {}};
  for (const auto& log : reduction.logs) {
    const std::string name = log.moisture_pct ? fmt::format("{:g} % moisture", *log.moisture_pct)
                                              : std::filesystem::path(log.source).filename().string();
    Series t{name, {}, {}, {}, "linespoints"};
    Series s = t;
    Series r = t;
    for (const auto& p : log.points) {
      for (Series* ser : {&t, &s, &r}) ser->x.push_back(p.gamma_dot_per_s.mean);
      t.y.push_back(p.tau_Pa.mean);
      t.y_error.push_back(p.tau_Pa.sd);
      s.y.push_back(p.sigma_Pa.mean);
      s.y_error.push_back(p.sigma_Pa.sd);
      r.y.push_back(p.ratio.mean);
      r.y_error.push_back(p.ratio.sd);
    }
    tau.series.push_back(std::move(t));
    sigma.series.push_back(std::move(s));
    ratio.series.push_back(std::move(r));
  }
  f.panels = {std::move(tau), std::move(sigma), std::move(ratio)};
  return f;
}

}  // namespace rheo::report
