#pragma once
// The reduced points as the outside world reads them: the JSON array of `rheo reduce --json`
// (whose field names other tools rely on: `rheo compare`, the store, the dry-run report), the
// CSV table, and the text table printed on the terminal.
#include <nlohmann/json.hpp>
#include <ostream>
#include <string>

#include "reduction/reduce.hpp"

namespace rheo::report {

// One object per setpoint per log, in log order then setpoint order. Undefined values (an SD or
// CI from one repetition, a p-value without a second log) are null.
nlohmann::ordered_json points_json(const reduction::Reduction& reduction);

void write_points_csv(const reduction::Reduction& reduction, std::ostream& out);

// The paper's table: moisture, speed, γ̇, τ, σ_n, τ/σ_n with SDs, repetitions and the ANOVA p.
void write_points_table(const reduction::Reduction& reduction, std::ostream& out);

// The reduction's parameters, for provenance: thresholds, policies, rig profile hashes.
nlohmann::ordered_json reduction_parameters_json(const reduction::Reduction& reduction,
                                                 const std::vector<profile::RigProfile>& rigs,
                                                 const reduction::ReduceOptions& options);

}  // namespace rheo::report
