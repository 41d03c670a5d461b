#pragma once
// Whether a record of the shear cell was taken on a bed that had finished spinning up.
//
// The lid is held in x, so over a record the mean of tau_bottom - tau_lid is the rate at which the
// bed's x-momentum P grows, per unit area (Newton's second law for the bed as a whole). In a steady
// state it is zero; after a rate change it is not until the new momentum has spread across the
// layer, which takes a strain growing as (h/d)^2 I (docs/dem.md, "Spin-up").
//
// Its noise is not that of a mean of independent samples: the mean of a derivative telescopes,
// mean = (P(T) - P(0)) / (A T), so on a spun-up bed its SD is at most sqrt(2) sd(P) / (A T) and falls
// as 1/T, not 1/sqrt(T). sd(P) is taken around a straight line through P(t), so that an
// accelerating bed's trend does not count as noise.
#include <vector>

namespace rheo::sim {

struct MomentumBalance {
  bool balanced = true;
  double mean_Pa = 0;  // mean tau_bottom - tau_lid over the record
  double se_Pa = 0;    // sqrt(2) sd(P about its trend) / (A T)
};

// `mean_difference_Pa`: mean tau_bottom - tau_lid over the record; `momentum_kg_m_s`: the bed's
// x-momentum at evenly spaced times over it; `area_m2`: the walls' stress area; `record_s`: its
// duration. Unbalanced only when the difference is both significant (beyond 3 SE) and larger than
// `tolerance` times |lid_tau_Pa|. Fewer than three momentum samples: balanced (nothing to judge).
MomentumBalance check_momentum_balance(double mean_difference_Pa, const std::vector<double>& momentum_kg_m_s,
                                       double area_m2, double record_s, double lid_tau_Pa, double tolerance);

}  // namespace rheo::sim
