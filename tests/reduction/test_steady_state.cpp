#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <vector>

#include "reduction/steady_state.hpp"

using namespace rheo;
using Catch::Matchers::Contains;

namespace {
struct Signal {
  std::vector<double> t, y;
};

// y = level + jump exp(-t / tau) + noise, sampled at rate_hz for duration_s.
Signal transient(double level, double jump, double tau_s, double noise_sd, double duration_s, double rate_hz,
                 unsigned seed = 7) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> gauss(0.0, 1.0);
  Signal s;
  for (int i = 0; i < static_cast<int>(duration_s * rate_hz); ++i) {
    const double t = i / rate_hz;
    s.t.push_back(t);
    s.y.push_back(level + jump * std::exp(-t / tau_s) + noise_sd * gauss(rng));
  }
  return s;
}

profile::SteadyState criteria() {
  profile::SteadyState c;
  c.window_s = 10;
  c.max_drift_N = 0.05;
  c.max_drift_rel = 0.0;
  c.max_sd_N = 0.10;
  c.max_sd_rel = 0.0;
  return c;
}

reduction::SteadyVerdict detect(const Signal& a, const Signal& b) {
  return reduction::find_steady_window(a.t, {a.y, b.y}, {"Fn_N", "Ft_N"}, criteria());
}
}  // namespace

TEST_CASE("window statistics recover a line's slope and the scatter about it") {
  std::vector<double> t, y;
  for (int i = 0; i <= 100; ++i) {
    t.push_back(i * 0.1);
    y.push_back(2.0 + 0.3 * t.back() + ((i % 2) ? 0.01 : -0.01));
  }
  auto s = reduction::window_stats(t, y, 0, t.size());
  CHECK(s.drift == Approx(0.3 * 10.0).epsilon(1e-3));
  CHECK(s.scatter == Approx(0.01).epsilon(0.02));
  CHECK(s.mean == Approx(2.0 + 0.3 * 5.0).epsilon(1e-3));
}

TEST_CASE("the detector skips a settling transient and keeps the steady rest") {
  const auto Fn = transient(5.0, 2.0, 5.0, 0.02, 60, 10, 1);
  const auto Ft = transient(8.0, -1.5, 3.0, 0.02, 60, 10, 2);
  auto v = detect(Fn, Ft);
  REQUIRE(v.window);
  const double start_s = Fn.t[v.window->first];
  // The window must start after the transient has mostly gone (2 e^{-t/5} < 0.1 N → t > 15 s),
  // and not much later than needed (it would waste data).
  CHECK(start_s > 10.0);
  CHECK(2.0 * std::exp(-start_s / 5.0) < 0.1);
  CHECK(start_s < 35.0);
  CHECK(v.window->end == Fn.t.size());
  double sum = 0;
  for (std::size_t i = v.window->first; i < v.window->end; ++i) sum += Fn.y[i];
  CHECK(sum / static_cast<double>(v.window->end - v.window->first) == Approx(5.0).margin(0.02));
}

TEST_CASE("a signal that is steady from the start is steady over the whole segment") {
  const auto Fn = transient(5.0, 0.0, 1.0, 0.02, 30, 10, 3);
  const auto Ft = transient(8.0, 0.0, 1.0, 0.02, 30, 10, 4);
  auto v = detect(Fn, Ft);
  REQUIRE(v.window);
  CHECK(v.window->first == 0);
  CHECK(v.window->length_s == Approx(29.9));
}

TEST_CASE("a segment that never settles is refused, saying which channel and why") {
  SECTION("drift") {
    auto Ft = transient(8.0, 0.0, 1.0, 0.01, 60, 10, 5);
    for (std::size_t i = 0; i < Ft.y.size(); ++i) Ft.y[i] += 0.02 * Ft.t[i];  // 0.2 N per 10 s: creep
    const auto Fn = transient(5.0, 0.0, 1.0, 0.01, 60, 10, 6);
    auto v = detect(Fn, Ft);
    CHECK_FALSE(v.window);
    CHECK_THAT(
        v.reason,
        Catch::Matches("never settles: Ft_N drifts \\+0\\.(19|20)\\d N over the last 10 s window \\(limit 0\\.050 N; "
                       "\\d+\\.\\d standard errors of the noise, limit 4\\)"));
  }
  SECTION("scatter") {
    const auto Fn = transient(5.0, 0.0, 1.0, 0.5, 60, 10, 7);
    const auto Ft = transient(8.0, 0.0, 1.0, 0.01, 60, 10, 8);
    auto v = detect(Fn, Ft);
    CHECK_FALSE(v.window);
    CHECK_THAT(v.reason, Contains("never settles: Fn_N scatters"));
  }
  SECTION("settles too late") {
    const auto Fn = transient(5.0, 3.0, 6.0, 0.01, 40, 10, 12);
    auto v = detect(Fn, Fn);
    CHECK_FALSE(v.window);
    CHECK_THAT(v.reason, Contains("settles too late: steady for only the last"));
  }
  SECTION("too short") {
    const auto Fn = transient(5.0, 0.0, 1.0, 0.01, 8, 10, 9);
    auto v = detect(Fn, Fn);
    CHECK_FALSE(v.window);
    CHECK_THAT(v.reason, Contains("shorter than the 10.0 s steady-state window"));
  }
}

TEST_CASE("a disturbance late in the segment moves the steady window after it") {
  auto Fn = transient(5.0, 0.0, 1.0, 0.01, 80, 10, 10);
  const auto Ft = transient(8.0, 0.0, 1.0, 0.01, 80, 10, 11);
  for (std::size_t i = 0; i < Fn.y.size(); ++i)
    if (Fn.t[i] >= 40 && Fn.t[i] < 41) Fn.y[i] += 2.0;  // a knock on the plate at t = 40 s
  auto v = detect(Fn, Ft);
  REQUIRE(v.window);
  // Windows that hold the knock are unsteady until one ends 10 s after it.
  CHECK(Fn.t[v.window->first] >= 50.9);
  CHECK(Fn.t[v.window->first] < 53.0);
}

namespace {
// y = final + (start − final) e^{−t/τ} + AR(1) noise e_i = φ e_{i−1} + √(1 − φ²) σ ξ_i, stationary
// from the first sample (e_0 ~ N(0, σ²)), so that σ is the marginal SD of the noise.
Signal ar1_signal(double final_value, double start_value, double tau_s, double phi, double sd, double duration_s,
                  double rate_hz, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> gauss(0.0, 1.0);
  Signal s;
  double e = sd * gauss(rng);
  const auto n = static_cast<int>(std::lround(duration_s * rate_hz));
  for (int i = 0; i < n; ++i) {
    const double t = i / rate_hz;
    if (i > 0) e = phi * e + std::sqrt(1 - phi * phi) * sd * gauss(rng);
    s.t.push_back(t);
    const double deterministic =
        tau_s > 0 ? final_value + (start_value - final_value) * std::exp(-t / tau_s) : final_value;
    s.y.push_back(deterministic + e);
  }
  return s;
}

// Thresholds for coloured force noise: a 40 s window (at φ = 0.8 a 10 s window holds about 11
// independent samples, too few to tell a τ = 20 s tail from the noise; 40 s holds about 44), a
// drift floor of 1 % of the level, drift significant beyond 4 autocorrelation-corrected standard
// errors (the profile default: every sample ends a window that is tested, so the detector makes
// hundreds of correlated tests per dwell), and a scatter limit above the noise (the scatter test
// is not what is being tried here).
profile::SteadyState coloured_noise_criteria() {
  profile::SteadyState c;
  c.window_s = 40;
  c.max_drift_N = 0.01;
  c.max_drift_rel = 0.01;
  c.drift_z = 4.0;
  c.max_sd_N = 0.01;
  c.max_sd_rel = 0.04;
  return c;
}

constexpr double level_N = 10.0;
constexpr double noise_sd_N = 0.015 * level_N;  // 1.5 % of the signal
constexpr double noise_ar1 = 0.8;               // AR(1) coefficient of the noise, sample to sample
constexpr double rate_hz = 10.0;
constexpr int seeds = 400;
}  // namespace

TEST_CASE("a stationary signal with AR(1) noise is found steady in at least 95 % of 60 s dwells") {
  int steady = 0;
  for (int seed = 1; seed <= seeds; ++seed) {
    const auto Fn = ar1_signal(level_N, level_N, 0, noise_ar1, noise_sd_N, 60, rate_hz, 1000 + 2 * seed);
    const auto Ft =
        ar1_signal(0.8 * level_N, 0.8 * level_N, 0, noise_ar1, 0.8 * noise_sd_N, 60, rate_hz, 1001 + 2 * seed);
    const auto v = reduction::find_steady_window(Fn.t, {Fn.y, Ft.y}, {"Fn_N", "Ft_N"}, coloured_noise_criteria());
    if (v.window) ++steady;
  }
  const double rate = static_cast<double>(steady) / seeds;
  INFO("steady in " << steady << " of " << seeds << " dwells");
  WARN("AR(1) stationary: steady in " << steady << " of " << seeds);
  CHECK(rate >= 0.95);
}

TEST_CASE("a first-order transient (tau = 20 s) under AR(1) noise is refused until 3 tau in at least 95 % of seeds") {
  // From a step: the signal starts at 70 % of its final value and approaches it with τ = 20 s
  // over a 180 s dwell. Refused means: no steady window, or one that starts at or after 3τ = 60 s,
  // when the transient's remaining 5 % of the step (1.5 % of the level) is the size of the noise.
  constexpr double tau_s = 20.0;
  int refused = 0;
  std::vector<double> starts;
  for (int seed = 1; seed <= seeds; ++seed) {
    const auto Fn = ar1_signal(level_N, 0.7 * level_N, tau_s, noise_ar1, noise_sd_N, 180, rate_hz, 5000 + 2 * seed);
    const auto Ft =
        ar1_signal(0.8 * level_N, 0.8 * level_N, 0, noise_ar1, 0.8 * noise_sd_N, 180, rate_hz, 5001 + 2 * seed);
    const auto v = reduction::find_steady_window(Fn.t, {Fn.y, Ft.y}, {"Fn_N", "Ft_N"}, coloured_noise_criteria());
    if (!v.window || Fn.t[v.window->first] >= 3 * tau_s) ++refused;
    if (v.window) starts.push_back(Fn.t[v.window->first]);
  }
  std::sort(starts.begin(), starts.end());
  INFO("refused until 3 tau in " << refused << " of " << seeds << " seeds");
  WARN("transient: refused until 3 tau in " << refused << " of " << seeds << "; median start "
                                            << (starts.empty() ? 0.0 : starts[starts.size() / 2]) << " s");
  CHECK(static_cast<double>(refused) / seeds >= 0.95);
}

TEST_CASE(
    "the live check (trailing_window_unsteady) refuses the transient until 3 tau and accepts the stationary signal") {
  // As the run engine calls it: after every amplifier block (here 0.2 s, two samples), on the
  // samples of the dwell so far.
  constexpr double tau_s = 20.0;
  constexpr int live_seeds = 200;
  int refused = 0, steady_at_end = 0;
  for (int seed = 1; seed <= live_seeds; ++seed) {
    const auto Fn = ar1_signal(level_N, 0.7 * level_N, tau_s, noise_ar1, noise_sd_N, 180, rate_hz, 7000 + 2 * seed);
    const auto Ft =
        ar1_signal(0.8 * level_N, 0.8 * level_N, 0, noise_ar1, 0.8 * noise_sd_N, 180, rate_hz, 7001 + 2 * seed);
    double first_steady_s = std::numeric_limits<double>::infinity();
    for (std::size_t end = 2; end <= Fn.t.size(); end += 2) {
      const std::span<const double> t(Fn.t.data(), end), a(Fn.y.data(), end), b(Ft.y.data(), end);
      if (!reduction::trailing_window_unsteady(t, {a, b}, {"Fn_N", "Ft_N"}, coloured_noise_criteria())) {
        first_steady_s = Fn.t[end - 1];
        break;
      }
    }
    if (first_steady_s >= 3 * tau_s) ++refused;
    const auto S = ar1_signal(level_N, level_N, 0, noise_ar1, noise_sd_N, 60, rate_hz, 9000 + 2 * seed);
    const auto T =
        ar1_signal(0.8 * level_N, 0.8 * level_N, 0, noise_ar1, 0.8 * noise_sd_N, 60, rate_hz, 9001 + 2 * seed);
    if (!reduction::trailing_window_unsteady(S.t, {S.y, T.y}, {"Fn_N", "Ft_N"}, coloured_noise_criteria()))
      ++steady_at_end;
  }
  WARN("live check: transient not called steady before 3 tau in "
       << refused << " of " << live_seeds << "; stationary steady at 60 s in " << steady_at_end);
  CHECK(refused >= live_seeds * 95 / 100);
  CHECK(steady_at_end >= live_seeds * 95 / 100);
}
