// The visit-level reduction: one row per steady window of a work segment, against values computed
// by hand from the plan's arithmetic (noise-free generated logs), and against Monte-Carlo
// spreads where a value is a statistic.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <numbers>
#include <random>

#include "examples/synthetic_rheometer.hpp"
#include "reduction/visits.hpp"

using namespace rheo;
using Catch::Matchers::Contains;
using Catch::Matchers::WithinAbs;
using Catch::Matchers::WithinRel;
using reduction::Leg;

namespace {
profile::RigProfile opalinski() {
  return profile::load_profile(std::filesystem::path(RHEO_SOURCE_DIR) / "hw-profiles/opalinski-2016.toml");
}

// Two speeds, two repetitions, no ramps and forces that settle at once, no noise: every row of a
// work dwell is its steady value, so every window and time is the plan's arithmetic. At 5 Hz
// (rows 0.2 s apart) a repetition is work 10 rpm rows 0-99 (t 0-19.8 s), work 20 rpm 100-199
// (20-39.8 s), idle plate lift 200-219, tare 10 rpm 220-319 (44-63.8 s), tare 20 rpm 320-419
// (64-83.8 s), idle plate lowering 420-439 (84-87.8 s); repetition 2 starts at row 440, t = 88 s.
examples::TestPlan exact_plan() {
  examples::TestPlan plan;
  plan.speeds_rpm = {10, 20};
  plan.repetitions = 2;
  plan.work_dwell_s = 20;
  plan.tare_dwell_s = 20;
  plan.ramp_s = 0;
  plan.plate_move_s = 4;
  plan.sample_rate_hz = 5;
  plan.settle_time_constant_s = 1e-3;
  plan.force_noise_N = 0;
  plan.height_noise_mm = 0;
  return plan;
}

// γ̇ = π d n / δ (Eq. 4) by hand, with δ as the log records it (4 decimals).
double gamma_dot_by_hand(const profile::RigProfile& rig, double rpm) {
  const auto truth = examples::steady_truth(rig, {}, {}, rpm);
  const double delta_mm = std::round(truth.bed_height_mm * 1e4) / 1e4;
  return std::numbers::pi * rig.geometry.mean_diameter_mm * (rpm / 60.0) / delta_mm;
}

const reduction::Visit& find_visit(const std::vector<reduction::Visit>& visits, double rpm, int rep, Leg leg) {
  for (const auto& v : visits)
    if (v.setpoint_rpm == rpm && v.rep == rep && v.leg == leg) return v;
  FAIL("no visit at " << rpm << " rpm, rep " << rep << ", leg " << reduction::to_string(leg));
  throw std::logic_error("unreachable");
}

// AR(1) noise, stationary from the first sample: e_i = φ e_{i−1} + √(1 − φ²) σ ξ_i.
class Ar1 {
 public:
  Ar1(double phi, double sd, std::uint64_t seed) : phi_(phi), sd_(sd), rng_(seed) { e_ = sd_ * gauss_(rng_); }
  double next() {
    const double out = e_;
    e_ = phi_ * e_ + std::sqrt(1 - phi_ * phi_) * sd_ * gauss_(rng_);
    return out;
  }

 private:
  double phi_, sd_, e_ = 0;
  std::mt19937_64 rng_;
  std::normal_distribution<double> gauss_{0.0, 1.0};
};
}  // namespace

TEST_CASE("window channel: mean, SD, lag-1 autocorrelation and the AR(1)-corrected SE by hand") {
  // Blocks of three, +1 +1 +1 −1 −1 −1, twenty blocks about 5: mean 5, SD √(60/59); of the 59
  // neighbour products 40 are +1 and 19 (block edges) −1, so r1 = 21/60 = 0.35. Bias-corrected
  // r = 0.35 + (1 + 3·0.35)/60 = 0.38416667, n_eff = 60 (1 − r)/(1 + r) = 26.694762191450933,
  // SE = √(60/59) / √n_eff = 0.19518057415180042.
  std::vector<double> y;
  for (int b = 0; b < 20; ++b)
    for (int i = 0; i < 3; ++i) y.push_back(5.0 + (b % 2 ? -1.0 : 1.0));
  const auto c = reduction::window_channel(y);
  CHECK(c.samples == 60);
  CHECK_THAT(c.mean, WithinRel(5.0, 1e-14));
  CHECK_THAT(c.sd, WithinRel(1.00843896817922148429, 1e-12));
  CHECK_THAT(c.lag1, WithinRel(0.35, 1e-12));
  CHECK_THAT(c.se, WithinRel(0.19518057415180042116, 1e-12));
  // Alternating signs: r1 = −1 is taken as 0, the SE is the plain SD/√n.
  const std::vector<double> alternating = {1, -1, 1, -1, 1, -1, 1, -1};
  const auto a = reduction::window_channel(alternating);
  CHECK(a.lag1 < -0.8);
  CHECK_THAT(a.se, WithinRel(std::sqrt(8.0 / 7.0) / std::sqrt(8.0), 1e-12));
}

TEST_CASE("visits of a small generated log: times, elapsed time, strain, means and Eqs. 1-4 by hand") {
  const auto rig = opalinski();
  const auto log = examples::generate_log(rig, {}, {}, exact_plan(), "semolina");
  const auto reduced = reduction::reduce_log(log, rig);
  const auto visits = reduction::visits_of(log, reduced, rig, 3);
  REQUIRE(visits.size() == 4);
  const double g10 = gamma_dot_by_hand(rig, 10), g20 = gamma_dot_by_hand(rig, 20);

  const auto& v0 = visits[0];  // rep 1, 10 rpm: rows 0-99
  CHECK(v0.log_index == 3);
  CHECK(v0.setpoint_rpm == 10);
  CHECK(v0.rep == 1);
  CHECK(v0.leg == Leg::up);
  CHECK(v0.visit_in_leg == 0);
  CHECK_THAT(v0.t_begin_s, WithinAbs(0.0, 1e-12));
  CHECK_THAT(v0.t_end_s, WithinAbs(19.8, 1e-12));
  CHECK_THAT(v0.t_mid_s, WithinAbs(9.9, 1e-12));
  CHECK_THAT(v0.elapsed_s, WithinAbs(9.9, 1e-12));
  CHECK_THAT(v0.strain, WithinRel(g10 * 9.9, 1e-9));
  CHECK_THAT(v0.strain_window, WithinRel(g10 * 19.8, 1e-9));
  CHECK(v0.Fn_N.samples == 100);
  CHECK(v0.steady_s == Approx(19.8));

  // rep 1, 20 rpm, rows 100-199: the 0.2 s between the last 10 rpm and first 20 rpm work rows is
  // sheared too (trapezoid of the two rates).
  const auto& v1 = visits[1];
  CHECK(v1.setpoint_rpm == 20);
  CHECK(v1.visit_in_leg == 1);
  CHECK_THAT(v1.t_mid_s, WithinAbs(29.9, 1e-12));
  CHECK_THAT(v1.strain, WithinRel(g10 * 19.8 + 0.5 * (g10 + g20) * 0.2 + g20 * 9.9, 1e-9));

  // rep 2, 10 rpm, rows 440-539 (t 88-107.8): tare and idle rows add no strain.
  const auto& v2 = visits[2];
  CHECK(v2.rep == 2);
  CHECK_THAT(v2.t_begin_s, WithinAbs(88.0, 1e-9));
  CHECK_THAT(v2.elapsed_s, WithinAbs(97.9, 1e-9));
  const double rep1_strain = g10 * 19.8 + 0.5 * (g10 + g20) * 0.2 + g20 * 19.8;
  CHECK_THAT(v2.strain, WithinRel(rep1_strain + g10 * 9.9, 1e-9));

  for (const auto& v : visits) {
    INFO("visit at " << v.setpoint_rpm << " rpm, rep " << v.rep);
    const auto truth = examples::steady_truth(rig, {}, {}, v.setpoint_rpm);
    // Noise-free: the window mean is the recorded steady value, its SD and SE nothing.
    CHECK_THAT(v.Fn_N.mean, WithinAbs(truth.Fn_N, 0.5e-4));
    CHECK_THAT(v.Ft_N.mean, WithinAbs(truth.Ft_N, 0.5e-4));
    CHECK_THAT(v.Ft_N.sd, WithinAbs(0.0, 1e-12));
    CHECK_THAT(v.n_rpm.mean, WithinAbs(v.setpoint_rpm, 1e-12));
    CHECK(v.Ft_variance_N2 == Approx(0.0).margin(1e-20));
    CHECK(v.Ft_dominant_hz == 0);
    // drive_freq_hz, the generated log's extra channel: f = p n i / 60, to 2 decimals.
    REQUIRE(v.extra.count("drive_freq_hz") == 1);
    const double f = std::round(rig.drive.motor_pole_pairs * v.setpoint_rpm * rig.drive.gear_ratio / 60.0 * 100) / 100;
    CHECK_THAT(v.extra.at("drive_freq_hz").mean, WithinRel(f, 1e-12));
    // Eqs. 1-4 on the means, with the same repetition's tare: the model's stresses (to the
    // recorded 4 decimals) and exactly what reduce_log computed.
    CHECK(v.tare.same_repetition);
    CHECK_THAT(v.tare.Ft_N, WithinAbs(truth.tare_Ft_N, 0.5e-4));
    CHECK_THAT(v.stresses.tau_Pa, WithinRel(truth.tau_Pa, 1e-4));
    CHECK_THAT(v.stresses.sigma_Pa, WithinRel(truth.sigma_Pa, 1e-4));
    CHECK_THAT(v.stresses.gamma_dot_per_s, WithinRel(gamma_dot_by_hand(rig, v.setpoint_rpm), 1e-12));
    CHECK_THAT(v.ratio, WithinRel(truth.ratio, 1e-4));
    const auto rp = std::find_if(reduced.repetitions.begin(), reduced.repetitions.end(),
                                 [&](const auto& p) { return p.segment_index == v.segment_index; });
    REQUIRE(rp != reduced.repetitions.end());
    CHECK_THAT(v.ratio, WithinRel(rp->ratio, 1e-12));
    CHECK_THAT(v.ratio_se, WithinAbs(0.0, 1e-12));
  }
}

TEST_CASE("visits name the tare matched and the tares recorded before and after the window") {
  const auto rig = opalinski();
  const auto log = examples::generate_log(rig, {}, {}, exact_plan(), "semolina");
  const auto visits = reduction::visits_of(log, reduction::reduce_log(log, rig), rig);
  // Tares at 10 rpm: rep 1 rows 220-319 (centre 53.9 s), rep 2 rows 660-759 (centre 141.9 s).
  const auto& first = find_visit(visits, 10, 1, Leg::up);
  CHECK_FALSE(first.tare_before);
  REQUIRE(first.tare_after);
  CHECK_THAT(first.tare_after->t_mid_s, WithinAbs(53.9, 1e-9));
  CHECK(first.tare_after->rep == 1);
  CHECK_THAT(first.tare_t_mid_s, WithinAbs(53.9, 1e-9));
  const auto& second = find_visit(visits, 10, 2, Leg::up);
  REQUIRE(second.tare_before);
  REQUIRE(second.tare_after);
  CHECK_THAT(second.tare_before->t_mid_s, WithinAbs(53.9, 1e-9));
  CHECK(second.tare_before->rep == 1);
  CHECK_THAT(second.tare_after->t_mid_s, WithinAbs(141.9, 1e-9));
  CHECK_THAT(second.tare_t_mid_s, WithinAbs(141.9, 1e-9));
  CHECK_THAT(second.tare_after->Ft_N, WithinAbs(second.tare.Ft_N, 1e-12));
}

TEST_CASE("an up-down sweep keeps its two legs apart in the visits, with and without the rep column") {
  const auto rig = opalinski();
  auto plan = exact_plan();
  plan.speeds_rpm = {10, 20, 30, 20, 10};
  for (const bool with_rep : {true, false}) {
    INFO("rep column: " << with_rep);
    auto log = examples::generate_log(rig, {}, {}, plan, "semolina");
    if (!with_rep) {
      log.rep.clear();
      std::erase(log.columns, std::string("rep"));
    }
    const auto visits = reduction::visits_of(log, reduction::reduce_log(log, rig), rig);
    REQUIRE(visits.size() == 10);
    for (int rep = 1; rep <= 2; ++rep) {
      // Way up 10, 20, 30; way down 20, 10, in the same repetition.
      const auto& up20 = find_visit(visits, 20, rep, Leg::up);
      const auto& down20 = find_visit(visits, 20, rep, Leg::down);
      CHECK(up20.visit_in_leg == 1);
      CHECK(down20.visit_in_leg == 0);
      CHECK(find_visit(visits, 30, rep, Leg::up).visit_in_leg == 2);
      CHECK(find_visit(visits, 10, rep, Leg::down).visit_in_leg == 1);
      CHECK(down20.t_mid_s > up20.t_mid_s + 20);
      // Each leg corrected by its own leg's tare, recorded later on the tare sweep's way down.
      CHECK(down20.tare.same_repetition);
      CHECK(down20.tare_t_mid_s > up20.tare_t_mid_s + 20);
      CHECK_THAT(up20.tare_after->t_mid_s, WithinAbs(up20.tare_t_mid_s, 1e-9));
    }
    int down = 0;
    for (const auto& v : visits) down += v.leg == Leg::down;
    CHECK(down == 4);
  }
}

TEST_CASE("every numeric extra channel is summarised over the window, and a text column is left out with a warning") {
  const auto rig = opalinski();
  auto log = examples::generate_log(rig, {}, {}, exact_plan(), "semolina");
  std::vector<std::string> temp, rh, note;
  for (std::size_t i = 0; i < log.rows(); ++i) {
    char text[32];
    std::snprintf(text, sizeof text, "%.3f", 20.0 + 0.01 * log.t_s[i]);  // 0.01 K per s
    temp.push_back(text);
    rh.push_back(i % 2 ? "41" : "43");
    note.push_back(i == 7 ? "door opened" : "0");
  }
  log.extra.emplace_back("temp_c", temp);
  log.extra.emplace_back("rh_pct", rh);
  log.extra.emplace_back("operator_note", note);
  std::vector<std::string> warnings;
  const auto visits = reduction::visits_of(log, reduction::reduce_log(log, rig), rig, 0, &warnings);
  REQUIRE(warnings.size() == 1);
  CHECK_THAT(warnings[0], Contains("'operator_note' is not numeric (data row 8: 'door opened')"));
  const auto& v = visits.at(0);  // rows 0-99, t = 0-19.8 s
  CHECK(v.extra.count("operator_note") == 0);
  REQUIRE(v.extra.count("temp_c") == 1);
  // A line 20 + 0.01 t over t = 0, 0.2, ..., 19.8: mean 20.099, SD 0.01 · 0.2 · √(100·101/12) = 0.0580230…
  CHECK_THAT(v.extra.at("temp_c").mean, WithinRel(20.099, 1e-9));
  CHECK_THAT(v.extra.at("temp_c").sd, WithinRel(0.002 * std::sqrt(100.0 * 101.0 / 12.0), 1e-6));
  CHECK(v.extra.at("temp_c").samples == 100);
  // 43, 41, 43, ... from row 0: mean 42 exactly over an even number of rows.
  CHECK_THAT(v.extra.at("rh_pct").mean, WithinRel(42.0, 1e-12));
}

TEST_CASE("the dominant frequency of F_t: an injected sine is found, noise alone gives 0") {
  std::mt19937_64 rng(11);
  std::normal_distribution<double> gauss(0.0, 1.0);
  constexpr double rate_hz = 10, sine_hz = 1.7;
  constexpr std::size_t n = 600;  // a 60 s window
  int found = 0, false_alarms_white = 0, false_alarms_red = 0;
  constexpr int seeds = 200;
  for (int s = 0; s < seeds; ++s) {
    std::vector<double> with_sine(n), white(n), red(n);
    Ar1 ar(0.8, 0.03, 900 + s);
    const double phase = 2 * std::numbers::pi * s / seeds;
    for (std::size_t i = 0; i < n; ++i) {
      const double t = static_cast<double>(i) / rate_hz;
      white[i] = 4.0 + 0.02 * gauss(rng);
      with_sine[i] = white[i] + 0.015 * std::sin(2 * std::numbers::pi * sine_hz * t + phase) + 0.002 * t;
      red[i] = 4.0 + ar.next();
    }
    const auto peak = reduction::dominant_frequency(with_sine, rate_hz);
    // Within half a Fourier bin (rate / n = 0.0167 Hz).
    if (std::abs(peak.frequency_hz - sine_hz) < 0.5 * rate_hz / n) ++found;
    false_alarms_white += reduction::dominant_frequency(white, rate_hz).frequency_hz != 0;
    false_alarms_red += reduction::dominant_frequency(red, rate_hz).frequency_hz != 0;
  }
  INFO("found " << found << ", false alarms white " << false_alarms_white << ", AR(1) " << false_alarms_red);
  WARN("dominant frequency: sine found in " << found << " of " << seeds << "; false peaks in white noise "
                                            << false_alarms_white << ", in AR(1) noise " << false_alarms_red);
  // Amplitude 0.015 N under 0.02 N white noise: peak/noise ≈ a² n / (8 σ²) = 42 with the Hann window.
  CHECK(found >= seeds * 95 / 100);
  CHECK(false_alarms_white <= seeds * 5 / 100);
  CHECK(false_alarms_red <= seeds * 5 / 100);
}

TEST_CASE("a visit reports the frequency of a sine injected into F_t") {
  const auto rig = opalinski();
  auto plan = exact_plan();
  plan.sample_rate_hz = 10;
  plan.work_dwell_s = 40;
  plan.force_noise_N = 0.02;
  plan.settle_time_constant_s = 0.5;
  auto log = examples::generate_log(rig, {}, {}, plan, "semolina");
  for (std::size_t i = 0; i < log.rows(); ++i)
    if (log.phase[i] == forcelog::Phase::work) log.Ft_N[i] += 0.02 * std::sin(2 * std::numbers::pi * 0.9 * log.t_s[i]);
  const auto visits = reduction::visits_of(log, reduction::reduce_log(log, rig), rig);
  REQUIRE_FALSE(visits.empty());
  for (const auto& v : visits) {
    INFO("visit at " << v.setpoint_rpm << " rpm, rep " << v.rep << ", " << v.Ft_N.samples << " samples");
    CHECK_THAT(v.Ft_dominant_hz, WithinAbs(0.9, 0.5 * 10.0 / static_cast<double>(v.Ft_N.samples)));
    // Variance: the sine's a²/2 plus the noise's σ².
    CHECK(v.Ft_variance_N2 == Approx(0.02 * 0.02 / 2 + 0.02 * 0.02).epsilon(0.25));
  }
}

TEST_CASE("the ratio's SE from the window SEs matches the Monte-Carlo SD of the ratio under AR(1) noise") {
  // One speed, one fill; F_n and F_t of the work rows carry independent AR(1) noise (φ = 0.8,
  // 10 Hz), the tare none, so that all the ratio's spread comes from the two window means. A 20 s
  // steady-state window: at φ = 0.8 the profile's 10 s window holds too few independent samples
  // to judge drift (see test_steady_state.cpp).
  auto rig = opalinski();
  rig.steady_state.window_s = 20;
  auto plan = exact_plan();
  plan.speeds_rpm = {50};
  plan.repetitions = 1;
  plan.work_dwell_s = 60;
  plan.tare_dwell_s = 30;
  plan.sample_rate_hz = 10;
  const auto clean = examples::generate_log(rig, {}, {}, plan, "semolina");
  constexpr int seeds = 300;
  std::vector<double> ratios, ses;
  for (int s = 0; s < seeds; ++s) {
    auto log = clean;
    Ar1 fn(0.8, 0.02, 100 + 2 * s), ft(0.8, 0.02, 101 + 2 * s);
    for (std::size_t i = 0; i < log.rows(); ++i)
      if (log.phase[i] == forcelog::Phase::work) {
        log.Fn_N[i] += fn.next();
        log.Ft_N[i] += ft.next();
      }
    // The detector may refuse a dwell now and then (it is not what is tried here): left out.
    reduction::ReduceOptions options;
    options.skip_unsteady = true;
    std::vector<reduction::Visit> visits;
    try {
      visits = reduction::visits_of(log, reduction::reduce_log(log, rig, options), rig);
    } catch (const std::runtime_error&) {
      continue;  // "no steady work segment to reduce"
    }
    if (visits.size() != 1) continue;
    ratios.push_back(visits[0].ratio);
    ses.push_back(visits[0].ratio_se);
  }
  REQUIRE(ratios.size() >= seeds * 9 / 10);
  const auto used = static_cast<double>(ratios.size());
  double mean = 0, mean_se = 0;
  for (std::size_t s = 0; s < ratios.size(); ++s) mean += ratios[s] / used, mean_se += ses[s] / used;
  double ss = 0;
  for (double r : ratios) ss += (r - mean) * (r - mean);
  const double mc_sd = std::sqrt(ss / (used - 1));
  INFO("Monte-Carlo SD " << mc_sd << ", mean propagated SE " << mean_se);
  WARN("ratio SE check: Monte-Carlo SD " << mc_sd << ", mean propagated SE " << mean_se << ", ratio "
                                         << mean_se / mc_sd);
  // 300 seeds estimate an SD to about ±4 %; the SE of one window is itself uncertain.
  CHECK(mean_se / mc_sd > 0.85);
  CHECK(mean_se / mc_sd < 1.15);
}

TEST_CASE("reduce_visits reduces each log and labels its visits with the log's position") {
  const auto rig = opalinski();
  auto dry = examples::generate_log(rig, {}, {}, exact_plan(), "semolina");
  examples::PowderModel moist;
  moist.moisture_pct = 18;
  auto wet = examples::generate_log(rig, moist, {}, exact_plan(), "semolina");
  dry.source = "dry.csv";
  wet.source = "wet.csv";
  const auto table = reduction::reduce_visits({dry, wet}, {rig, rig});
  REQUIRE(table.visits.size() == 8);
  for (std::size_t i = 0; i < 8; ++i) {
    CHECK(table.visits[i].log_index == i / 4);
    CHECK(table.visits[i].log == (i < 4 ? "dry.csv" : "wet.csv"));
  }
  CHECK(table.visits[5].moisture_pct == 18.0);
  // Wetter powder, higher μ_s: a higher ratio at the same speed.
  CHECK(table.visits[4].ratio > table.visits[0].ratio);
  CHECK_THROWS_AS(reduction::reduce_visits({dry}, {}), std::invalid_argument);
}

TEST_CASE("a steady window with a gap in its samples gets no dominant frequency, and a warning naming the row") {
  const auto rig = opalinski();
  auto plan = exact_plan();
  plan.sample_rate_hz = 10;
  plan.force_noise_N = 0.02;
  auto log = examples::generate_log(rig, {}, {}, plan, "semolina");
  for (std::size_t i = 0; i < log.rows(); ++i) {
    if (log.phase[i] == forcelog::Phase::work) log.Ft_N[i] += 0.05 * std::sin(2 * std::numbers::pi * 0.9 * log.t_s[i]);
    if (i >= 100) log.t_s[i] += 1.0;  // a lost second (an amplifier gap) 10 s into the first dwell
  }
  std::vector<std::string> warnings;
  const auto visits = reduction::visits_of(log, reduction::reduce_log(log, rig), rig, 0, &warnings);
  REQUIRE(visits.size() == 4);
  CHECK(visits[0].Ft_dominant_hz == 0);
  REQUIRE(warnings.size() == 1);
  CHECK_THAT(warnings[0], Contains("work segment at 10 rpm (rep 1): samples not evenly spaced") &&
                              Contains("data row 101, t = 11 s, after 1.1 s"));
  CHECK_THAT(visits[1].Ft_dominant_hz, WithinAbs(0.9, 0.05));  // the other windows are unaffected
}
