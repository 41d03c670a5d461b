#pragma once
// An independent generator of visit tables for the diagnosis's statistical tests: a lab's design
// (normal stresses, repetitions, speeds, up-down legs) with the instrument's scatter (fill
// offsets, visit noise, window SEs), a calibration offset that is not physics, and effects written
// in forms that differ from the candidates' own (e.g. cohesion lost as 1 − exp(−k/γ̇), not as a
// logistic; drift as a random walk plus a trend). The force-log-level generator is prove/.
#include <cmath>
#include <functional>
#include <random>
#include <string>
#include <vector>

#include "diagnose/diagnosis.hpp"
#include "profile/rig_profile.hpp"

namespace rheo::diagnose::testing {

struct Design {
  std::vector<double> sigma_Pa = {8000};
  std::vector<double> delta_mm = {3.0};  // one per log (cycled)
  std::vector<double> speeds_rpm = {5, 10, 20, 30, 50, 75, 100, 125, 150, 200, 250, 300};
  int repetitions = 3;
  bool up_down = false;
  double visit_sd = 0.004;  // τ/σ scatter of a visit beyond its window SE
  double fill_sd = 0.006;   // τ/σ offset of a fill
  double window_se = 0.0015;
  double level = 0.05, scale = 1.1;  // calibration offset: measured = level + scale · sim
  double dwell_s = 60;
  std::vector<double> moisture_pct;  // one per log (cycled); empty: unknown
  bool tare_first_last = false;      // tares only at the lowest and highest speed, interpolated between
  bool temperature = false;          // a temp_c channel: the band warms with the shear power, with a lag
  double curve_I0 = 0.08;            // the test curve's μ(I) scale: smaller is steeper at low rates
  // The bed height as the LVDT gives it: each fill's own level (a bed is weighed in, never to the
  // µm) and a visit scatter; 0 keeps every visit at the nominal δ, without an SE.
  double height_fill_sd_mm = 0, height_visit_sd_mm = 0;
};

// The simulated curve of the tests: a mild μ(I)-like rise, at σ 8 kPa.
inline SimulatedCurve test_curve(double I0 = 0.08) {
  SimulatedCurve c;
  c.source = "test curve";
  c.sigma_Pa = 8000;
  c.particle_d_mm = 0.3;
  c.particle_density_kg_m3 = 1450;
  for (double g : {1.0, 3.0, 10.0, 30.0, 60.0, 100.0, 200.0, 400.0, 800.0}) {
    const double I = g * 0.3e-3 * std::sqrt(1450 / 8000.0);
    c.points.push_back({g, 0.27 + 0.25 * I / (I + I0), 0, 0.8});
  }
  return c;
}

inline double test_curve_at(const SimulatedCurve& c, double g) {
  const auto& p = c.points;
  if (g <= p.front().gamma_dot_per_s) return p.front().ratio;
  if (g >= p.back().gamma_dot_per_s) return p.back().ratio;
  for (std::size_t k = 1; k < p.size(); ++k) {
    if (g <= p[k].gamma_dot_per_s) {
      const double w =
          std::log(g / p[k - 1].gamma_dot_per_s) / std::log(p[k].gamma_dot_per_s / p[k - 1].gamma_dot_per_s);
      return p[k - 1].ratio + w * (p[k].ratio - p[k - 1].ratio);
    }
  }
  return p.back().ratio;
}

// What an effect adds to a visit's true τ/σ, given its conditions.
struct VisitConditions {
  double gamma_dot_per_s, sigma_Pa, n_rpm, delta_mm, elapsed_s, tare_gap_s;
  int log, rep;
  double moisture_pct, temp_c, Ft_N;
  double lowest_rpm, highest_rpm;
  double scale;                               // the calibration scale, for effects on the simulated curve
  std::function<double(double)> sim_at_rate;  // the simulated τ/σ at a rate, at this visit's σ
};
using Effect = std::function<double(const VisitConditions&, std::mt19937_64&)>;
// How much looser than the simulated packing the bed is at a visit (Δφ > 0 lifts the bed).
using PackingLoss = std::function<double(const VisitConditions&)>;

inline profile::RigProfile test_rig() {
  profile::RigProfile r;
  r.id = "opalinski-2016";
  r.geometry.outer_radius_mm = 55;
  r.geometry.inner_radius_mm = 40;
  r.geometry.mean_diameter_mm = 95;
  r.geometry.moment_arm_mm = 175;
  r.geometry.plate_weight_N = 15.83;
  return r;
}

inline DiagnosisInput make_input(const Design& d, const Effect& effect, std::uint64_t seed,
                                 const PackingLoss& packing_loss = {}) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> z(0, 1);
  DiagnosisInput in;
  in.curves = {test_curve(d.curve_I0)};
  in.seed = seed;
  const auto& curve = in.curves.front();
  const double pi = 3.14159265358979;
  for (std::size_t log = 0; log < d.sigma_Pa.size(); ++log) {
    in.rigs.push_back(test_rig());
    in.log_sources.push_back("log" + std::to_string(log + 1) + ".csv");
    const double delta = d.delta_mm[log % d.delta_mm.size()];
    double t = 0, temp_c = 20;
    for (int rep = 1; rep <= d.repetitions; ++rep) {
      const double fill = d.fill_sd * z(rng);
      const double fill_height_mm =
          d.height_fill_sd_mm > 0 ? d.height_fill_sd_mm * z(rng) : 0.0;  // no draw: the other tests keep their streams
      std::vector<std::pair<double, reduction::Leg>> order;
      for (double n : d.speeds_rpm) order.push_back({n, d.up_down ? reduction::Leg::up : reduction::Leg::single});
      if (d.up_down)
        for (auto it = d.speeds_rpm.rbegin() + 1; it != d.speeds_rpm.rend(); ++it)
          order.push_back({*it, reduction::Leg::down});
      const double work_total = static_cast<double>(order.size()) * d.dwell_s;
      int k = 0;
      for (const auto& [n, leg] : order) {
        t += d.dwell_s;
        const double sigma = d.sigma_Pa[log] * (1 + 0.003 * z(rng));
        const double gamma = pi * 95e-3 * n / 60.0 / (delta * 1e-3);  // Eq. 4
        const double sim = test_curve_at(curve, gamma * std::sqrt(curve.sigma_Pa / sigma));
        const double moisture = d.moisture_pct.empty() ? std::nan("") : d.moisture_pct[log % d.moisture_pct.size()];
        // The band's temperature: first-order approach to 20 °C + 0.4 K per kW/m³ of shear power.
        const double power_kW_m3 = (d.level + d.scale * sim) * sigma * gamma / 1000.0;
        temp_c = temp_c + (20 + 0.4 * power_kW_m3 - temp_c) * (1 - std::exp(-d.dwell_s / 240.0));
        VisitConditions c{gamma,
                          sigma,
                          n,
                          delta,
                          t,
                          -(work_total - k * d.dwell_s) - 60,
                          static_cast<int>(log),
                          rep,
                          moisture,
                          temp_c,
                          (d.level + d.scale * sim) * sigma / 1800.0,
                          d.speeds_rpm.front(),
                          d.speeds_rpm.back(),
                          d.scale,
                          [&curve, &curve_sigma = curve.sigma_Pa, sigma](double g) {
                            return test_curve_at(curve, g * std::sqrt(curve_sigma / sigma));
                          }};
        double ratio = d.level + d.scale * sim + fill + d.visit_sd * z(rng) + d.window_se * z(rng);
        if (effect) ratio += effect(c, rng);
        reduction::Visit v;
        v.log = in.log_sources.back();
        v.log_index = log;
        v.setpoint_rpm = n;
        v.rep = rep;
        v.leg = leg;
        v.t_mid_s = t;
        v.elapsed_s = t;
        v.tare_t_mid_s = t - c.tare_gap_s;
        v.stresses.gamma_dot_per_s = gamma;
        v.stresses.sigma_Pa = sigma;
        v.stresses.tau_Pa = ratio * sigma;
        v.ratio = ratio;
        v.ratio_se = d.window_se;
        v.n_rpm.mean = n;
        v.delta_mm.mean = delta;
        if (d.height_visit_sd_mm > 0) {
          // A bed of fixed mass stands at δ ∝ 1/φ (catalogue B10): the test curve's φ is 0.8.
          const double loss = packing_loss ? packing_loss(c) : 0.0;
          v.delta_mm.mean = (delta + fill_height_mm) * 0.8 / (0.8 - loss) + d.height_visit_sd_mm * z(rng);
          v.delta_mm.se = 0.3 * d.height_visit_sd_mm;
        }
        v.Ft_N.mean = ratio * sigma / 1800.0;
        v.tare.lower_rpm = v.tare.upper_rpm = n;
        if (d.tare_first_last && n != d.speeds_rpm.front() && n != d.speeds_rpm.back()) {
          v.tare.interpolated = true;
          v.tare.lower_rpm = d.speeds_rpm.front();
          v.tare.upper_rpm = d.speeds_rpm.back();
        }
        if (std::isfinite(moisture)) v.moisture_pct = moisture;
        if (d.temperature) v.extra["temp_c"] = {temp_c + 0.05 * z(rng), 0.05, 0.01, 300};
        in.visits.visits.push_back(v);
        ++k;
      }
      t += work_total + 120;  // the tares and the refill
    }
  }
  return in;
}

}  // namespace rheo::diagnose::testing
