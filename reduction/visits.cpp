#include "reduction/visits.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <complex>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string_view>

#include "core/line_fit.hpp"

namespace rheo::reduction {
namespace {

// Probability that noise alone puts some periodogram ordinate above the detection level.
constexpr double false_peak_probability = 0.001;

bool parse_number(std::string_view text, double& out) {
  const char* begin = text.data();
  const char* end = begin + text.size();
  if (begin != end && *begin == '+') ++begin;  // from_chars refuses a leading '+'
  auto [ptr, ec] = std::from_chars(begin, end, out);
  return ec == std::errc() && ptr == end && std::isfinite(out);
}

// In-place iterative radix-2 FFT; x.size() must be a power of two.
void fft(std::vector<std::complex<double>>& x) {
  const std::size_t n = x.size();
  for (std::size_t i = 1, j = 0; i < n; ++i) {
    std::size_t bit = n >> 1;
    for (; j & bit; bit >>= 1) j ^= bit;
    j ^= bit;
    if (i < j) std::swap(x[i], x[j]);
  }
  for (std::size_t len = 2; len <= n; len <<= 1) {
    const double angle = -2 * std::numbers::pi / static_cast<double>(len);
    const std::complex<double> step(std::cos(angle), std::sin(angle));
    for (std::size_t i = 0; i < n; i += len) {
      std::complex<double> w(1.0);
      for (std::size_t k = 0; k < len / 2; ++k) {
        const auto u = x[i + k], v = x[i + k + len / 2] * w;
        x[i + k] = u + v;
        x[i + k + len / 2] = u - v;
        w *= step;
      }
    }
  }
}

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

// Cumulative nominal strain at every row: the trapezoid rule on γ̇ between consecutive work rows.
std::vector<double> cumulative_strain(const forcelog::ForceLog& log, const profile::Geometry& g) {
  const std::size_t n = log.rows();
  std::vector<double> strain(n, 0.0), rate(n, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    if (log.phase[i] != forcelog::Phase::work) continue;
    if (!(log.delta_mm[i] > 0))
      throw std::runtime_error(
          fmt::format("{}: data row {} (t = {:g} s): 'delta_mm' is {:g}; Eq. 4 (the shear rate, "
                      "for the visits' strain) needs a positive bed height on work rows",
                      log.source, i + 1, log.t_s[i], log.delta_mm[i]));
    rate[i] = shear_rate_per_s(g, log.n_rpm[i], log.delta_mm[i]);  // γ̇ = π d n / δ, Opalinski et al. 2016, Eq. 4
  }
  for (std::size_t i = 1; i < n; ++i) {
    const bool sheared = log.phase[i - 1] == forcelog::Phase::work && log.phase[i] == forcelog::Phase::work;
    strain[i] = strain[i - 1] + (sheared ? 0.5 * (rate[i - 1] + rate[i]) * (log.t_s[i] - log.t_s[i - 1]) : 0.0);
  }
  return strain;
}

// The cumulative strain at time t, linear between rows (exact while γ̇ is constant).
double strain_at(const forcelog::ForceLog& log, const std::vector<double>& strain, double t) {
  const auto it = std::lower_bound(log.t_s.begin(), log.t_s.end(), t);
  if (it == log.t_s.begin()) return strain.front();
  if (it == log.t_s.end()) return strain.back();
  const auto i = static_cast<std::size_t>(it - log.t_s.begin());
  const double t0 = log.t_s[i - 1], t1 = log.t_s[i];
  return strain[i - 1] + (strain[i] - strain[i - 1]) * (t - t0) / (t1 - t0);
}

struct NumericExtra {
  std::string name;
  std::vector<double> values;
};

std::vector<NumericExtra> numeric_extras(const forcelog::ForceLog& log, std::vector<std::string>* warnings) {
  std::vector<NumericExtra> out;
  for (const auto& [name, texts] : log.extra) {
    NumericExtra e{name, std::vector<double>(texts.size())};
    bool numeric = true;
    for (std::size_t i = 0; i < texts.size() && numeric; ++i) {
      if (!parse_number(texts[i], e.values[i])) {
        numeric = false;
        if (warnings)
          warnings->push_back(fmt::format("{}: column '{}' is not numeric (data row {}: '{}'); left out of the visits",
                                          log.source, name, i + 1, texts[i]));
      }
    }
    if (numeric) out.push_back(std::move(e));
  }
  return out;
}

}  // namespace

WindowChannel window_channel(std::span<const double> y) {
  WindowChannel c;
  c.samples = y.size();
  if (y.empty()) return c;
  const double n = static_cast<double>(y.size());
  // Summed about the first sample, so that a constant channel (a setpoint) comes out exact.
  double sum = 0;
  for (double v : y) sum += v - y.front();
  c.mean = y.front() + sum / n;
  if (y.size() < 2) return c;
  double ss = 0, lag = 0;
  for (std::size_t i = 0; i < y.size(); ++i) {
    const double d = y[i] - c.mean;
    ss += d * d;
    if (i + 1 < y.size()) lag += d * (y[i + 1] - c.mean);
  }
  c.sd = std::sqrt(ss / (n - 1));
  c.lag1 = ss > 0 ? lag / ss : 0.0;
  // The lag-1 estimate with the mean removed is biased low by about (1 + 3 r) / n (Marriott &
  // Pope 1954); r < 0 is taken as 0 so that the SE never claims more than n independent samples.
  const double r = std::clamp(c.lag1 + (1 + 3 * std::max(0.0, c.lag1)) / n, 0.0, 0.99);
  const double n_eff = std::clamp(n * (1 - r) / (1 + r), 1.0, n);  // AR(1) effective sample size
  c.se = c.sd / std::sqrt(n_eff);
  return c;
}

SpectralPeak dominant_frequency(std::span<const double> y, double sample_rate_hz) {
  SpectralPeak peak;
  const std::size_t n = y.size();
  if (n < 16 || !(sample_rate_hz > 0)) return peak;
  // The least-squares line comes off first: a residual drift would otherwise be the largest
  // "peak", at the lowest frequency.
  const double nd = static_cast<double>(n);
  const LineFit line = fit_line_to_index(y);
  const double mx = 0.5 * (nd - 1), my = line.mean, slope = line.slope, residual_ss = line.residual_ss;
  // A constant signal (rounding noise only) has no spectrum worth the name.
  if (std::sqrt(residual_ss / nd) <= 1e-12 * std::max(1.0, std::abs(my))) return peak;
  std::size_t size = 1;
  while (size < n) size <<= 1;
  std::vector<std::complex<double>> x(size, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    const double hann = 0.5 - 0.5 * std::cos(2 * std::numbers::pi * static_cast<double>(i) / (nd - 1));
    x[i] = hann * (y[i] - my - slope * (static_cast<double>(i) - mx));
  }
  fft(x);
  const std::size_t bins = size / 2;
  std::vector<double> power(bins + 1);
  for (std::size_t k = 0; k <= bins; ++k) power[k] = std::norm(x[k]);

  // The noise background is the AR(1) spectrum of the window's own lag-1 autocorrelation r,
  // S(f) ∝ 1 / (1 + r² − 2 r cos 2πf/fs), scaled to the median ordinate so that a line does not
  // lift it (the test of a line over red noise of Mann & Lees 1996). Force noise is coloured: a
  // flat background would call its low-frequency end a peak.
  double lag = 0, var = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double e = y[i] - my - slope * (static_cast<double>(i) - mx);
    var += e * e;
    if (i + 1 < n) lag += e * (y[i + 1] - my - slope * (static_cast<double>(i + 1) - mx));
  }
  const double r = std::clamp(lag / var, 0.0, 0.95);
  const double per_bin = static_cast<double>(size) / nd;               // padded bins per Fourier bin
  const auto lobe = static_cast<std::size_t>(std::ceil(2 * per_bin));  // the Hann main lobe round DC
  std::vector<double> shape(bins + 1, 0.0), scaled;
  for (std::size_t k = lobe; k <= bins; ++k) {
    const double w = 2 * std::numbers::pi * static_cast<double>(k) / static_cast<double>(size);
    shape[k] = 1.0 / (1 + r * r - 2 * r * std::cos(w));
    scaled.push_back(power[k] / shape[k]);
  }
  if (scaled.size() < 8) return peak;
  const double level = median(scaled) / std::numbers::ln2;  // an exponential's median is ln 2 times its mean
  if (!(level > 0)) return peak;
  double best = 0;
  std::size_t best_k = 0;
  for (std::size_t k = lobe; k < bins; ++k) {
    const double ratio = power[k] / (level * shape[k]);
    if (ratio > best) {
      best = ratio;
      best_k = k;
    }
  }
  peak.peak_to_noise = best;
  // Ordinates over the background are exponential: the largest of M = n/2 independent ones
  // exceeds x with probability about M e^{-x}.
  const double threshold = std::log(0.5 * nd / false_peak_probability);
  if (best_k == 0 || best < threshold) return peak;
  // Parabolic interpolation of the peak between the padded bins.
  double offset = 0;
  const double a = power[best_k - 1], b = power[best_k], c = power[best_k + 1];
  if (a + c - 2 * b < 0) offset = std::clamp(0.5 * (a - c) / (a - 2 * b + c), -0.5, 0.5);
  peak.frequency_hz = (static_cast<double>(best_k) + offset) * sample_rate_hz / static_cast<double>(size);
  return peak;
}

std::vector<Visit> visits_of(const forcelog::ForceLog& log, const LogReduction& reduced, const profile::RigProfile& rig,
                             std::size_t log_index, std::vector<std::string>* warnings) {
  std::vector<Visit> visits;
  if (log.rows() == 0) return visits;
  const auto& g = rig.geometry;
  const std::vector<double> strain = cumulative_strain(log, g);
  const std::vector<NumericExtra> extras = numeric_extras(log, warnings);

  std::vector<RecordedTare> recorded;
  for (const auto& s : reduced.segments) {
    if (s.segment.phase != forcelog::Phase::tare || !s.steady) continue;
    recorded.push_back({s.segment.setpoint_rpm, s.segment.rep, 0.5 * (s.steady_begin_s + s.t_end_s), s.Fn_N.mean,
                        s.Ft_N.mean, s.segment.leg});
  }

  for (std::size_t index = 0; index < reduced.segments.size(); ++index) {
    const SegmentResult& s = reduced.segments[index];
    if (s.segment.phase != forcelog::Phase::work || !s.steady) continue;
    const auto rp = std::find_if(reduced.repetitions.begin(), reduced.repetitions.end(),
                                 [&](const RepetitionPoint& p) { return p.segment_index == index; });
    if (rp == reduced.repetitions.end()) continue;  // reduce_log kept no point for it (it said why)

    const std::size_t a = s.segment.first_row + s.steady->first, b = s.segment.first_row + s.steady->end;
    auto window = [&](const std::vector<double>& v) { return std::span<const double>(v.data() + a, b - a); };
    Visit v;
    v.log = log.source;
    v.log_index = log_index;
    v.moisture_pct = log.moisture_pct;
    v.setpoint_rpm = s.segment.setpoint_rpm;
    v.rep = s.segment.rep;
    v.leg = s.segment.leg;
    v.visit_in_leg = s.segment.visit_in_leg;
    v.segment_index = index;
    v.t_begin_s = log.t_s[a];
    v.t_end_s = log.t_s[b - 1];
    v.t_mid_s = 0.5 * (v.t_begin_s + v.t_end_s);
    v.elapsed_s = v.t_mid_s - log.t_s.front();
    v.strain = strain_at(log, strain, v.t_mid_s);
    v.strain_window = strain[b - 1] - strain[a];

    v.Fn_N = window_channel(window(log.Fn_N));
    v.Ft_N = window_channel(window(log.Ft_N));
    v.delta_mm = window_channel(window(log.delta_mm));
    v.n_rpm = window_channel(window(log.n_rpm));
    for (const auto& e : extras) v.extra[e.name] = window_channel(window(e.values));
    v.Ft_variance_N2 = v.Ft_N.sd * v.Ft_N.sd;
    const double span_s = v.t_end_s - v.t_begin_s;
    if (b - a > 1 && span_s > 0) {
      // The periodogram takes the samples as evenly spaced; a gap (a lost amplifier block) would
      // fold the spectrum, so such a window gets no dominant frequency, and says why.
      const double dt = span_s / static_cast<double>(b - a - 1);
      std::size_t gap = 0;
      for (std::size_t i = a + 1; i < b && !gap; ++i)
        if (std::abs(log.t_s[i] - log.t_s[i - 1] - dt) > 0.1 * dt) gap = i;
      if (gap) {
        if (warnings)
          warnings->push_back(
              fmt::format("{}: work segment at {:g} rpm (rep {}): samples not evenly spaced in the steady "
                          "window (data row {}, t = {:g} s, after {:g} s); no dominant frequency of Ft_N",
                          log.source, v.setpoint_rpm, v.rep, gap + 1, log.t_s[gap], log.t_s[gap] - log.t_s[gap - 1]));
      } else {
        const SpectralPeak peak = dominant_frequency(window(log.Ft_N), 1.0 / dt);
        v.Ft_dominant_hz = peak.frequency_hz;
        v.Ft_peak_to_noise = peak.peak_to_noise;
      }
    }

    v.tare = rp->tare;
    v.tare_t_mid_s = rp->tare.t_mid_s;
    for (const auto& t : recorded) {
      if (!same_setpoint(t.setpoint_rpm, v.setpoint_rpm, rig.speed.resolution_rpm)) continue;
      if (t.t_mid_s < v.t_begin_s && (!v.tare_before || t.t_mid_s > v.tare_before->t_mid_s)) v.tare_before = t;
      if (t.t_mid_s > v.t_end_s && (!v.tare_after || t.t_mid_s < v.tare_after->t_mid_s)) v.tare_after = t;
    }

    const CellReadings readings{v.Fn_N.mean, v.Ft_N.mean, v.tare.Fn_N, v.tare.Ft_N, v.delta_mm.mean, v.n_rpm.mean};
    v.stresses = cell_stresses(g, readings);  // Opalinski et al. 2016, Eqs. 1-4
    v.ratio = v.stresses.tau_Pa / v.stresses.sigma_Pa;
    // R = τ/σ with τ = k (F_t − f_t) (Eq. 3) and σ = (W + F_n − f_n)/A (Eqs. 1-2, signed F_n):
    // ∂R/∂F_t = k/σ, ∂R/∂F_n = −R/(A σ); first-order propagation of the two window SEs.
    const double k = shear_stress_Pa(g, 1.0, 0.0), area = annulus_area_m2(g);
    const double dR_dFt = k / v.stresses.sigma_Pa, dR_dFn = -v.ratio / (area * v.stresses.sigma_Pa);
    v.ratio_se = std::hypot(dR_dFt * v.Ft_N.se, dR_dFn * v.Fn_N.se);
    v.steady_s = rp->steady_s;
    visits.push_back(std::move(v));
  }
  return visits;
}

VisitTable reduce_visits(const std::vector<forcelog::ForceLog>& logs, const std::vector<profile::RigProfile>& rigs,
                         const ReduceOptions& options) {
  if (logs.size() != rigs.size()) throw std::invalid_argument("reduce_visits: one rig profile per log");
  VisitTable table;
  for (std::size_t i = 0; i < logs.size(); ++i) {
    const LogReduction reduced = reduce_log(logs[i], rigs[i], options);
    table.warnings.insert(table.warnings.end(), reduced.warnings.begin(), reduced.warnings.end());
    auto visits = visits_of(logs[i], reduced, rigs[i], i, &table.warnings);
    table.visits.insert(table.visits.end(), std::make_move_iterator(visits.begin()),
                        std::make_move_iterator(visits.end()));
  }
  return table;
}

}  // namespace rheo::reduction
