#include "reduction/tare.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <stdexcept>

#include "reduction/segments.hpp"

namespace rheo::reduction {

namespace {
double mean_t_mid(const std::vector<TareReading>& readings) {
  double sum = 0;
  for (const auto& r : readings) sum += r.t_mid_s;
  return readings.empty() ? 0.0 : sum / static_cast<double>(readings.size());
}
}  // namespace

void TareTable::add(double setpoint_rpm, int rep, double Fn_N, double Ft_N, Leg leg, double t_mid_s) {
  for (auto& p : points_) {
    if (same_setpoint(p.setpoint_rpm, setpoint_rpm, resolution_rpm_)) {
      const double k = static_cast<double>(p.readings.size());
      p.Fn_N = (p.Fn_N * k + Fn_N) / (k + 1);
      p.Ft_N = (p.Ft_N * k + Ft_N) / (k + 1);
      p.readings.push_back({rep, Fn_N, Ft_N, leg, t_mid_s});
      return;
    }
  }
  points_.push_back({setpoint_rpm, Fn_N, Ft_N, {{rep, Fn_N, Ft_N, leg, t_mid_s}}});
  std::sort(points_.begin(), points_.end(),
            [](const auto& a, const auto& b) { return a.setpoint_rpm < b.setpoint_rpm; });
}

TareMatch TareTable::match(double setpoint_rpm, int rep, std::optional<Leg> leg) const {
  for (const auto& p : points_) {
    if (!same_setpoint(p.setpoint_rpm, setpoint_rpm, resolution_rpm_)) continue;
    if (rep > 0 && leg)
      for (const auto& r : p.readings)
        if (r.rep == rep && r.leg == *leg)
          return {r.Fn_N, r.Ft_N, true, false, p.setpoint_rpm, p.setpoint_rpm, r.t_mid_s};
    for (const auto& r : p.readings)
      if (rep > 0 && r.rep == rep) return {r.Fn_N, r.Ft_N, true, false, p.setpoint_rpm, p.setpoint_rpm, r.t_mid_s};
    return {p.Fn_N, p.Ft_N, false, false, p.setpoint_rpm, p.setpoint_rpm, mean_t_mid(p.readings)};
  }
  const TarePoint* below = nullptr;
  const TarePoint* above = nullptr;
  for (const auto& p : points_) {
    if (p.setpoint_rpm < setpoint_rpm) below = &p;
    if (p.setpoint_rpm > setpoint_rpm && !above) above = &p;
  }
  if (!below || !above) {
    std::string have;
    for (const auto& p : points_) have += fmt::format("{}{:g}", have.empty() ? "" : ", ", p.setpoint_rpm);
    throw std::domain_error(fmt::format("no tare brackets {:g} rpm (tares recorded at: {})", setpoint_rpm,
                                        have.empty() ? "none" : have + " rpm"));
  }
  const double w = (setpoint_rpm - below->setpoint_rpm) / (above->setpoint_rpm - below->setpoint_rpm);
  std::vector<TareReading> both = below->readings;
  both.insert(both.end(), above->readings.begin(), above->readings.end());
  return {below->Fn_N + w * (above->Fn_N - below->Fn_N),
          below->Ft_N + w * (above->Ft_N - below->Ft_N),
          false,
          true,
          below->setpoint_rpm,
          above->setpoint_rpm,
          mean_t_mid(both)};
}

}  // namespace rheo::reduction
