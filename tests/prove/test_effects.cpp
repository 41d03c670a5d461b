// Each hidden effect moves what its mechanism says it moves, seen through the whole chain
// (record_log -> rheo-forcelog/1 in memory -> reduction::reduce_log), on the synthetic test curve.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <map>

#include "prove/recording.hpp"
#include "reduction/reduce.hpp"
#include "synthetic_test_curve.hpp"

using namespace rheo;
using namespace rheo::prove;

namespace {

struct Reduced {
  std::map<double, double> ratio, gamma_dot, sigma;
  RecordedLog recorded;
};

LogDesign plain_design(double added_load_N = 0, double height_mm = 3) {
  LogDesign d;
  d.speeds_rpm = {5, 10, 20, 40, 75, 125, 200, 300};
  d.tare_speeds_rpm = d.speeds_rpm;
  d.repetitions = 2;
  d.added_load_N = added_load_N;
  d.bed_height_mm = height_mm;
  return d;
}

LogRecordingOptions quiet() {
  LogRecordingOptions o;
  o.outlier_probability = 0;
  return o;
}

Reduced run(const LogDesign& design, const Hidden& hidden, std::uint64_t seed = 7,
            const LogRecordingOptions& options = quiet()) {
  static const auto curve = test::synthetic_test_curve();
  static const auto rig = test::test_rig();
  Reduced r;
  r.recorded = record_log(design, hidden, Calibration{}, curve, rig, seed, options);
  const auto reduced = reduction::reduce_log(r.recorded.log, rig);
  for (const auto& p : reduced.points) {
    r.ratio[p.setpoint_rpm] = p.ratio.mean;
    r.gamma_dot[p.setpoint_rpm] = p.gamma_dot_per_s.mean;
    r.sigma[p.setpoint_rpm] = p.sigma_Pa.mean;
  }
  return r;
}

Hidden hidden(const std::string& id) {
  Hidden h;
  h.effect = id;
  return h;
}

}  // namespace

TEST_CASE("a null log reduces to the simulated curve mapped through the inertial number", "[prove]") {
  const auto curve = test::synthetic_test_curve();
  for (double load : {0.0, 30.0}) {
    const auto r = run(plain_design(load), hidden("none"));
    REQUIRE(r.ratio.size() == 8);
    for (const auto& [rpm, ratio] : r.ratio) {
      const double expected = curve.ratio_at(r.gamma_dot.at(rpm) * std::sqrt(curve.sigma_Pa / r.sigma.at(rpm)));
      INFO("load " << load << " N, " << rpm << " rpm");
      CHECK(ratio == Approx(expected).margin(0.006));
    }
  }
}

TEST_CASE("capillary cohesion raises τ/σ more at low σ, as 1/σ", "[prove]") {
  const auto curve = test::synthetic_test_curve();
  const MaterialConstants m;
  Hidden h = hidden("capillary_cohesion");
  h.wet_contact_share = 400 / capillary_cohesion_Pa(m, 14, 1);  // 400 Pa at 14 %
  CHECK(capillary_cohesion_Pa(m, 14, h.wet_contact_share) == Approx(400));
  CHECK(capillary_cohesion_Pa(m, 17, 1) > capillary_cohesion_Pa(m, 11, 1));  // more free water, larger bridges
  const double base_lo = bed_ratio(Hidden{}, {}, curve, m, 50, 7600, 14, 22, 14);
  const double base_hi = bed_ratio(Hidden{}, {}, curve, m, 50, 22000, 14, 22, 14);
  const double lo = bed_ratio(h, {}, curve, m, 50, 7600, 14, 22, 14) - base_lo;
  const double hi = bed_ratio(h, {}, curve, m, 50, 22000, 14, 22, 14) - base_hi;
  CHECK(lo == Approx(400.0 / 7600).epsilon(1e-6));
  CHECK(lo / hi == Approx(22000.0 / 7600).epsilon(1e-6));

  // Through the chain: the excess over the null log at 20 rpm.
  const double null_lo = run(plain_design(0), hidden("none")).ratio.at(20);
  const double null_hi = run(plain_design(30), hidden("none")).ratio.at(20);
  const double ex_lo = run(plain_design(0), h).ratio.at(20) - null_lo;
  const double ex_hi = run(plain_design(30), h).ratio.at(20) - null_hi;
  CHECK(ex_lo > 2 * ex_hi);
  CHECK(ex_hi > 0.005);

  // Formation-limited bridges: the cohesion is lost above γ̇* = k_t/τ_f.
  h.formation_time_s = h.contact_time_k / 50;
  const double slow =
      bed_ratio(h, {}, curve, m, 5, 7600, 14, 22, 14) - bed_ratio(Hidden{}, {}, curve, m, 5, 7600, 14, 22, 14);
  const double fast =
      bed_ratio(h, {}, curve, m, 500, 7600, 14, 22, 14) - bed_ratio(Hidden{}, {}, curve, m, 500, 7600, 14, 22, 14);
  CHECK(slow > 0.9 * 400 / 7600);
  CHECK(fast < 0.2 * 400 / 7600);
}

TEST_CASE("motor slip lowers the true speed more at high torque, and the current follows the torque", "[prove]") {
  Hidden h = hidden("motor_slip");
  h.slip_rpm_per_N = 0.8;
  auto with_current = [](double load) {
    auto d = plain_design(load);
    d.current_channel = true;
    return d;
  };
  const auto null_lo = run(with_current(0), hidden("none")), null_hi = run(with_current(30), hidden("none"));
  const auto slip_lo = run(with_current(0), h), slip_hi = run(with_current(30), h);
  // The curve rises with rate: a slower true speed reads as a lower τ/σ at the set speed,
  // more under the higher load (higher torque) and at low speed (slip in rpm is fixed).
  const double d_lo = null_lo.ratio.at(5) - slip_lo.ratio.at(5);
  const double d_hi = null_hi.ratio.at(5) - slip_hi.ratio.at(5);
  CHECK(d_lo > 0.005);
  CHECK(d_hi > 1.5 * d_lo);
  CHECK(null_hi.ratio.at(300) - slip_hi.ratio.at(300) < 0.5 * d_hi);
  // n_rpm keeps the setpoint.
  const auto& log = slip_hi.recorded.log;
  for (std::size_t i = 0; i < log.rows(); ++i)
    if (log.phase[i] == forcelog::Phase::work && i > 0 && log.phase[i - 1] == forcelog::Phase::work)
      REQUIRE(log.n_rpm[i] == log.setpoint_rpm[i]);
  auto mean_current = [](const RecordedLog& r, double rpm) {
    const auto& l = r.log;
    const auto it =
        std::find_if(l.extra.begin(), l.extra.end(), [](const auto& c) { return c.first == "drive_current_a"; });
    REQUIRE(it != l.extra.end());
    double sum = 0;
    int n = 0;
    for (std::size_t i = 0; i < l.rows(); ++i)
      if (l.phase[i] == forcelog::Phase::work && l.setpoint_rpm[i] == rpm) {
        sum += std::stod(std::string(it->second[i]));
        ++n;
      }
    return sum / n;
  };
  CHECK(mean_current(slip_hi.recorded, 75) > mean_current(slip_lo.recorded, 75) + 0.01);
}

TEST_CASE("shear localisation reads as a higher rate, more in the thicker bed", "[prove]") {
  Hidden h = hidden("shear_localisation");
  h.band_width_mm = 1.5;
  const auto null3 = run(plain_design(0, 3), hidden("none")), null5 = run(plain_design(0, 5), hidden("none"));
  const auto loc3 = run(plain_design(0, 3), h), loc5 = run(plain_design(0, 5), h);
  // τ/σ rises 0.1 per decade: ×2 in rate is +0.030, ×3.33 is +0.052.
  CHECK(loc3.ratio.at(40) - null3.ratio.at(40) == Approx(0.1 * std::log10(3.0 / 1.5)).margin(0.006));
  CHECK(loc5.ratio.at(40) - null5.ratio.at(40) == Approx(0.1 * std::log10(5.0 / 1.5)).margin(0.006));
}

TEST_CASE("wall slip caps τ/σ at μ_w", "[prove]") {
  Hidden h = hidden("wall_slip");
  h.mu_w = 0.45;
  h.mu_w_clog_rise = 0;
  const auto r = run(plain_design(), h);
  CHECK(r.ratio.at(300) < 0.455);
  CHECK(r.ratio.at(300) > 0.43);
  CHECK(r.ratio.at(5) == Approx(run(plain_design(), hidden("none")).ratio.at(5)).margin(0.004));
}

TEST_CASE("seal friction's load part survives the lifted tare, its speed part a tare at two speeds", "[prove]") {
  Hidden h = hidden("seal_friction");
  h.seal_load_N_per_kPa = 0.02;
  h.seal_stribeck_N = 0.2;
  h.seal_stribeck_rpm = 30;
  const auto null = run(plain_design(), hidden("none"));
  const auto every = run(plain_design(), h);
  auto first_last = plain_design();
  first_last.tare_speeds_rpm = {5, 300};
  const auto sparse = run(first_last, h);
  const auto null_sparse = run(first_last, hidden("none"));
  // Load part: 0.02 N/kPa · 7.6 kPa ≈ 0.15 N at speed, ×3 at low speed (Stribeck).
  CHECK(every.ratio.at(300) - null.ratio.at(300) > 0.02);
  CHECK(every.ratio.at(5) - null.ratio.at(5) > 2 * (every.ratio.at(300) - null.ratio.at(300)));
  // The null's linear seal interpolates exactly between two tares; the Stribeck part does not.
  CHECK(null_sparse.ratio.at(40) == Approx(null.ratio.at(40)).margin(0.004));
  CHECK(sparse.ratio.at(20) < every.ratio.at(20) - 0.01);  // the 5 rpm tare's Stribeck part, carried on
}

TEST_CASE("frictional heating warms the bed with the shear power and lowers τ/σ", "[prove]") {
  Hidden h = hidden("frictional_heating");
  h.dratio_dT_per_K = 0.005;
  auto d = plain_design();
  d.temp_channel = true;
  const auto null = run(d, hidden("none"));
  const auto hot = run(d, h);
  CHECK(null.recorded.max_temperature_C > 24);  // the bed warms in every case ...
  CHECK(null.ratio.at(300) ==
        Approx(run(plain_design(), hidden("none")).ratio.at(300)).margin(0.004));  // ... the null does not care
  CHECK(null.ratio.at(300) - hot.ratio.at(300) > 0.005);
  CHECK(null.ratio.at(5) - hot.ratio.at(5) < 0.5 * (null.ratio.at(300) - hot.ratio.at(300)));
  const auto& log = hot.recorded.log;
  REQUIRE(std::find(log.columns.begin(), log.columns.end(), "temp_c") != log.columns.end());
}

TEST_CASE("moisture loss dries the bed, lowers τ/σ with time and records moisture_after_pct", "[prove]") {
  Hidden h = hidden("moisture_loss");
  h.drying_rate_per_s = 2e-4;
  const auto dry = run(plain_design(), h);
  const auto null = run(plain_design(), hidden("none"));
  CHECK(dry.recorded.moisture_after_pct < 13.5);
  REQUIRE(dry.recorded.log.find_metadata("moisture_after_pct"));
  CHECK(std::stod(*dry.recorded.log.find_metadata("moisture_after_pct")) < 13.5);
  CHECK(null.ratio.at(300) - dry.ratio.at(300) > null.ratio.at(5) - dry.ratio.at(5));  // later visits drier
  CHECK(null.ratio.at(300) - dry.ratio.at(300) > 0.003);
}

TEST_CASE("load-cell drift moves a repeated reference speed with time", "[prove]") {
  Hidden h = hidden("load_cell_drift");
  h.drift_N_per_h = 0.4;
  h.drift_walk_N_per_sqrt_h = 0;
  auto d = plain_design();
  d.repetitions = 1;
  const auto curve = test::synthetic_test_curve();
  const auto rig = test::test_rig();
  const auto rec = record_log(d, h, {}, curve, rig, 3, quiet());
  const auto null = record_log(d, hidden("none"), {}, curve, rig, 3, quiet());
  // The last tare (plate lifted: no bed, no fill scatter) is off by the drift at its time.
  double sum = 0, sum_null = 0, t_sum = 0;
  int n = 0;
  for (std::size_t i = 0; i < rec.log.rows(); ++i)
    if (rec.log.phase[i] == forcelog::Phase::tare && rec.log.setpoint_rpm[i] == 300) {
      sum += rec.log.Ft_N[i];
      sum_null += null.log.Ft_N[i];
      t_sum += rec.log.t_s[i];
      ++n;
    }
  REQUIRE(n > 0);
  CHECK(std::abs(sum - sum_null) / n == Approx(0.4 * t_sum / n / 3600).margin(0.006));
}

TEST_CASE("the drift walk is its own random stream and wanders by minutes", "[prove]") {
  Hidden h = hidden("load_cell_drift");
  h.drift_N_per_h = 0;
  h.drift_walk_N_per_sqrt_h = 0.3;
  auto d = plain_design();
  const auto curve = test::synthetic_test_curve();
  const auto rig = test::test_rig();
  LogRecordingOptions clean;
  clean.force_noise_N = 0;
  clean.height_noise_mm = 0;
  clean.fill_scatter = 0;
  clean.height_scatter_mm = 0;
  clean.quantise = false;
  clean.outlier_probability = 0;
  LogRecordingOptions lumpy = clean;
  lumpy.outlier_probability = 1;  // every visit draws a lump's size: the instrument's stream moves on
  const auto a = record_log(d, h, {}, curve, rig, 11, clean), b = record_log(d, h, {}, curve, rig, 11, lumpy);
  const auto null = record_log(d, hidden("none"), {}, curve, rig, 11, clean);
  // With the plate lifted no lump acts, so the tares read the same zero walk in both recordings.
  std::vector<double> walk;
  for (std::size_t i = 0; i < a.log.rows(); ++i) {
    if (a.log.phase[i] != forcelog::Phase::tare) continue;
    CHECK(a.log.Ft_N[i] == b.log.Ft_N[i]);
    walk.push_back(a.log.Ft_N[i] - null.log.Ft_N[i]);
  }
  REQUIRE(walk.size() > 100);
  // Between knots the walk is a straight line (zero second differences within a minute), and it
  // does move: a step of 0.3 N/√h × √(1/60 h) = 0.039 N SD per minute.
  const double first = walk.front(), last = walk.back();
  CHECK(std::abs(last - first) > 1e-4);
  int straight = 0;
  for (std::size_t i = 2; i < walk.size(); ++i)
    if (std::abs(walk[i] - 2 * walk[i - 1] + walk[i - 2]) < 2e-4) ++straight;
  CHECK(straight > static_cast<int>(0.8 * static_cast<double>(walk.size())));
}

TEST_CASE("centrifugal weakening grows as n²", "[prove]") {
  Hidden h = hidden("centrifugal_vibration");
  h.weakening_at_300rpm = 0.05;
  const auto null = run(plain_design(), hidden("none")), vib = run(plain_design(), h);
  const double d300 = null.ratio.at(300) - vib.ratio.at(300), d75 = null.ratio.at(75) - vib.ratio.at(75);
  CHECK(d300 == Approx(0.05 * null.ratio.at(300)).margin(0.005));
  CHECK(d75 < 0.25 * d300);
}

TEST_CASE("the bulk effects move τ/σ the way their laws say", "[prove]") {
  const auto curve = test::synthetic_test_curve();
  const MaterialConstants m;
  auto excess = [&](const Hidden& h, double gd, double sigma, double X = 14, double T = 22) {
    return bed_ratio(h, {}, curve, m, gd, sigma, X, T, 14) - bed_ratio(Hidden{}, {}, curve, m, gd, sigma, X, T, 14);
  };
  Hidden lub = hidden("bridge_lubrication");
  lub.eta_Pa_s = 0.01;
  CHECK(excess(lub, 300, 7600) > excess(lub, 30, 7600));
  CHECK(excess(lub, 300, 7600) > excess(lub, 300, 22000));
  // Collapse on J = η γ̇/σ: the same J gives the same excess.
  CHECK(excess(lub, 300, 7600) == Approx(excess(lub, 300 * 22000 / 7600.0, 22000)));

  Hidden rdf = hidden("rate_dependent_friction");
  rdf.friction_drop = 0.2;
  rdf.slip_speed_c_m_s = 0.3 * 50 * 0.3e-3;
  CHECK(excess(rdf, 5, 7600) > -0.01);
  CHECK(excess(rdf, 500, 7600) < -0.08);
  CHECK(excess(rdf, 500, 7600) == Approx(excess(rdf, 500, 22000)));  // independent of σ

  Hidden inert = hidden("inertial_rheology");
  inert.mu2_minus_mus = 0.3;
  CHECK(excess(inert, 300, 7600) > excess(inert, 300, 22000));
  CHECK(excess(inert, 300, 7600) == Approx(excess(inert, 300 * std::sqrt(22000 / 7600.0), 22000)));  // collapse on I

  Hidden coh = hidden("cohesive_rheology");
  coh.cohesion_Pa = 300;
  coh.fade_I = 0.01;
  CHECK(excess(coh, 5, 7600) == Approx(300 / 7600.0).epsilon(0.01));
  CHECK(excess(coh, 300, 7600) < 0.1 * excess(coh, 5, 7600));

  Hidden soft = hidden("grain_softening");
  soft.soft_friction_drop = 0.2;
  CHECK(excess(soft, 50, 7600, 17) < excess(soft, 50, 7600, 11) - 0.05);   // wetter: Tg below the test temperature
  CHECK(excess(soft, 50, 7600, 14, 35) < excess(soft, 50, 7600, 14, 22));  // warmer: same

  Hidden roll = hidden("rolling_resistance");
  roll.mu_r = 0.05;
  CHECK(excess(roll, 50, 7600) == Approx(excess(roll, 300, 22000)));  // a level, nothing else
}

TEST_CASE("dilatancy raises the bed beyond the curve's 1/φ, more at high I", "[prove]") {
  Hidden h = hidden("dilatancy");
  h.dphi_dI = 0.5;
  const auto null = run(plain_design(), hidden("none"));
  const auto dil = run(plain_design(), h);
  auto mean_height = [](const Reduced& r, double rpm) {
    const auto& l = r.recorded.log;
    double sum = 0;
    int n = 0;
    for (std::size_t i = 0; i < l.rows(); ++i)
      if (l.phase[i] == forcelog::Phase::work && l.setpoint_rpm[i] == rpm) sum += l.delta_mm[i], ++n;
    return sum / n;
  };
  const double rise300 = mean_height(dil, 300) - mean_height(null, 300);
  const double rise5 = mean_height(dil, 5) - mean_height(null, 5);
  CHECK(rise300 > 0.02);
  CHECK(rise5 < 0.3 * rise300);
  CHECK(dil.ratio.at(75) == Approx(null.ratio.at(75)).margin(0.004));  // steady τ/σ unchanged
}

TEST_CASE("radial variation smears a sharp feature of the curve over the annulus", "[prove]") {
  // A curve with a step of -0.1 between 99 and 101 1/s (made for this test): at a nominal 94.5 1/s
  // (57 rpm at δ = 3 mm) the mean radius sees the upper plateau, the outer ring the lower one.
  BedCurve step;
  step.source = "step test curve";
  step.sigma_Pa = 7578;  // the plate alone: no rate mapping
  step.points = {{1, 0.5, 0.8}, {99, 0.5, 0.8}, {101, 0.4, 0.8}, {1000, 0.4, 0.8}};
  const auto rig = test::test_rig();
  LogDesign d = plain_design();
  d.speeds_rpm = {10, 57, 150};
  d.tare_speeds_rpm = d.speeds_rpm;
  Hidden h = hidden("radial_rate_variation");
  h.taper_mm = 0;
  auto options = quiet();
  options.fill_scatter = 0;
  auto ratio_at = [&](const Hidden& hid, double rpm) {
    const auto rec = record_log(d, hid, {}, step, rig, 11, options);
    for (const auto& p : reduction::reduce_log(rec.log, rig).points)
      if (p.setpoint_rpm == rpm) return p.ratio.mean;
    return 0.0;
  };
  CHECK(ratio_at(hidden("none"), 57) == Approx(0.5).margin(0.003));
  const double smeared = ratio_at(h, 57);
  CHECK(smeared < 0.497);
  CHECK(smeared > 0.47);
  CHECK(ratio_at(h, 10) == Approx(0.5).margin(0.003));
  h.taper_mm = 0.5;  // thinner at the outer radius: more of the torque beyond the step
  CHECK(ratio_at(h, 57) < smeared - 0.005);
}

TEST_CASE("a fill's dilation from rest moves the sheared bed and leaves the poured height", "[prove]") {
  // The pour leaves its own packing and shearing forgets it: the dilation shift scales every
  // sheared height of the fill by the same factor, and the plate-on rows before the first speed
  // (the poured bed) not at all.
  const LogRecordingOptions clean = noise_free_recording();
  LogRecordingOptions dilated = clean;
  dilated.dilation_shift = 0.02;
  const auto a = run(plain_design(), hidden("none"), 7, clean).recorded.log;
  const auto b = run(plain_design(), hidden("none"), 7, dilated).recorded.log;
  REQUIRE(a.rows() == b.rows());
  CHECK(b.delta_mm[2] == Approx(a.delta_mm[2]).epsilon(1e-12));  // the first idle rows: poured
  int checked = 0;
  for (std::size_t i = 1; i < a.rows(); ++i) {
    // The last sample of each work segment, settled: 1.02 times the undilated bed.
    const bool last_of_work = a.phase[i - 1] == forcelog::Phase::work && a.phase[i] != forcelog::Phase::work;
    if (!last_of_work) continue;
    CHECK(b.delta_mm[i - 1] / a.delta_mm[i - 1] == Approx(1.02).epsilon(2e-4));
    ++checked;
  }
  CHECK(checked == 16);  // 8 speeds × 2 fills
  // With the scatter on, two fills of one log stand at different dilations.
  LogRecordingOptions scattered = clean;
  scattered.dilation_scatter = 0.01;
  const auto c = run(plain_design(), hidden("none"), 7, scattered).recorded.log;
  std::vector<double> at_300;
  for (std::size_t i = 1; i < c.rows(); ++i)
    if (c.phase[i - 1] == forcelog::Phase::work && c.phase[i] != forcelog::Phase::work && c.setpoint_rpm[i - 1] == 300)
      at_300.push_back(c.delta_mm[i - 1] / a.delta_mm[i - 1]);
  REQUIRE(at_300.size() == 2);
  CHECK(std::abs(at_300[0] - at_300[1]) > 1e-4);
  CHECK(std::abs(at_300[0] - 1) < 0.04);  // four SDs
}

TEST_CASE("a noise-free recording does not depend on its seed, whatever the effect's own noise", "[prove]") {
  // A truth's footprint comes from noise-free recordings; an effect's own noise (wall slip's slip
  // events) left on there moved the reduction's steady windows and was counted as footprint.
  const LogRecordingOptions clean = noise_free_recording();
  for (const char* id : {"wall_slip", "centrifugal_vibration", "rate_dependent_friction"}) {
    Hidden h = hidden(id);
    h.mu_w = 0.2;
    h.weakening_at_300rpm = 0.05;
    h.friction_drop = 0.2;
    INFO(id);
    const auto a = run(plain_design(), h, 7, clean).recorded.log;
    const auto b = run(plain_design(), h, 8, clean).recorded.log;
    CHECK(a.Ft_N == b.Ft_N);
    LogRecordingOptions noisy_effect = clean;
    noisy_effect.effect_noise = true;
    CHECK(run(plain_design(), h, 7, noisy_effect).recorded.log.Ft_N !=
          run(plain_design(), h, 8, noisy_effect).recorded.log.Ft_N);
  }
}
