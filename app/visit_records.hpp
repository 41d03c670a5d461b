#pragma once
// The visits of a reduction as the store keeps them (store::VisitRecord): shared by `rheo reduce
// --db` and the dry run's report, so that both store the same rows.
#include <cmath>
#include <vector>

#include "reduction/visits.hpp"
#include "report/visits.hpp"
#include "store/records.hpp"

namespace rheo::app {

inline std::vector<store::VisitRecord> visit_records(const reduction::VisitTable& table) {
  const auto extras = report::extra_channels(table);
  std::vector<store::VisitRecord> out;
  for (const auto& v : table.visits) {
    store::VisitRecord r;
    r.log_index = static_cast<std::int64_t>(v.log_index);
    r.log_source = v.log;
    r.setpoint_rpm = v.setpoint_rpm;
    r.rep = v.rep;
    r.leg = reduction::to_string(v.leg);
    r.visit_in_leg = v.visit_in_leg;
    r.t_begin_s = v.t_begin_s;
    r.t_end_s = v.t_end_s;
    r.t_mid_s = v.t_mid_s;
    r.elapsed_s = v.elapsed_s;
    r.strain = v.strain;
    r.gamma_dot_per_s = v.stresses.gamma_dot_per_s;
    r.sigma_Pa = v.stresses.sigma_Pa;
    r.tau_Pa = v.stresses.tau_Pa;
    if (std::isfinite(v.ratio)) r.ratio = v.ratio;
    if (std::isfinite(v.ratio_se)) r.ratio_se = v.ratio_se;
    r.row_json = report::visit_json(v, extras).dump();
    out.push_back(std::move(r));
  }
  return out;
}

}  // namespace rheo::app
