#pragma once
// The contact parts of the paper's model (Opalinski et al. 2016, Eqs. 11-17, with the corrections
// in docs/reference/opalinski-2016.md) and the rolling resistances of Ai et al. (2011). Each is registered by name in
// contact_registry.cpp; formulas and their sources are in contact_parts.cpp.
#include <cmath>

#include "sim/contact.hpp"

namespace rheo::sim {

// Effective elastic constants of a contact between two grains of one material.
struct ElasticPair {
  double youngs_eff_Pa = 0;  // E* = 1 / ((1-nu_i^2)/E_i + (1-nu_j^2)/E_j)
  double shear_eff_Pa = 0;   // G* = 1 / ((2-nu_i)/G_i + (2-nu_j)/G_j)
  double poisson = 0;
};
ElasticPair elastic_pair(double shear_modulus_Pa, double poisson);

// Hertz normal force F = 4/3 E* sqrt(R*) overlap^{3/2}: the paper's Eq. 12 with the exponent
// 3/2 of Hertz theory and PFC's manual (Eq. 12 prints sqrt(overlap)).
class HertzNormal final : public ContactPart {
 public:
  explicit HertzNormal(ElasticPair elastic) : elastic_(elastic) {}
  std::string name() const override { return "hertz"; }
  ContactStage stage() const override { return ContactStage::normal_elastic; }
  void apply(const ContactGeometry& c, ContactHistory& h, ContactForce& f) const override;
  double critical_time_step_s(const ContactScale& scale) const override;
  // Tangent stiffness dF/d(overlap) = 2 E* a at the normal force F_n (for time steps and tests).
  double tangent_stiffness_N_m(double radius_eff_m, double normal_force_N) const;
  const ElasticPair& elastic() const { return elastic_; }

 private:
  ElasticPair elastic_;
};

// Viscous normal damping with the coefficient from a normal restitution coefficient e, as
// LAMMPS pair granular `damping tsuji`: F_d = -sqrt(2) alpha(e) sqrt(m* k) v_n, k = 4/3 E* a
// (the sqrt(2) that LAMMPS 2021 lacks; the LAMMPS input generator converts e for it).
class TsujiDamping final : public ContactPart {
 public:
  TsujiDamping(ElasticPair elastic, double restitution);
  std::string name() const override { return "tsuji"; }
  ContactStage stage() const override { return ContactStage::normal_damping; }
  void apply(const ContactGeometry& c, ContactHistory& h, ContactForce& f) const override;
  double critical_time_step_s(const ContactScale& scale) const override;
  double alpha() const { return alpha_; }                    // sqrt(2) alpha(e)
  double stiffness_sqrt() const { return stiffness_sqrt_; }  // sqrt(4/3 E*)
  static double alpha_of_restitution(double restitution);

 private:
  ElasticPair elastic_;
  double alpha_;
  double stiffness_sqrt_;  // sqrt(4/3 E*)
};

// Mindlin tangential spring with history, incremental as in PFC: dF_t = -k_t v_t dt with
// k_t = 8 G* a, which equals PFC's k_s = 2 (3 G^2 (1-nu) R~ |F_n|)^{1/3} / (2-nu), R~ = 2R*.
class MindlinTangential final : public ContactPart {
 public:
  explicit MindlinTangential(ElasticPair elastic) : elastic_(elastic) {}
  std::string name() const override { return "mindlin"; }
  ContactStage stage() const override { return ContactStage::tangential; }
  void apply(const ContactGeometry& c, ContactHistory& h, ContactForce& f) const override;
  double critical_time_step_s(const ContactScale& scale) const override;
  const ElasticPair& elastic() const { return elastic_; }

 private:
  ElasticPair elastic_;
};

// Coulomb sliding: |F_t| <= mu |F_n|; the spring is cut back to the limit while sliding.
class CoulombFriction final : public ContactPart {
 public:
  explicit CoulombFriction(double friction) : friction_(friction) {}
  std::string name() const override { return "coulomb"; }
  ContactStage stage() const override { return ContactStage::tangential; }
  void apply(const ContactGeometry& c, ContactHistory& h, ContactForce& f) const override;
  double friction() const { return friction_; }

 private:
  double friction_;
};

// Ai et al. (2011) type A, constant directional torque: M_r = -mu_r R* |F_n| sign(omega_rel).
class RollingConstantTorque final : public ContactPart {
 public:
  explicit RollingConstantTorque(double rolling_friction) : rolling_friction_(rolling_friction) {}
  std::string name() const override { return "rolling_a"; }
  ContactStage stage() const override { return ContactStage::rolling; }
  void apply(const ContactGeometry& c, ContactHistory& h, ContactForce& f) const override;

 private:
  double rolling_friction_;
};

// Ai et al. (2011) type C, elastic-plastic spring-dashpot: k_r = 2.25 k_n mu_r^2 R*^2,
// |M_k| <= mu_r R* |F_n|, dashpot C_r = eta_r 2 sqrt(I_r k_r) switched off at full mobilisation.
class RollingElasticPlastic final : public ContactPart {
 public:
  RollingElasticPlastic(double rolling_friction, double rolling_damping)
      : rolling_friction_(rolling_friction), rolling_damping_(rolling_damping) {}
  std::string name() const override { return "rolling_c"; }
  ContactStage stage() const override { return ContactStage::rolling; }
  void apply(const ContactGeometry& c, ContactHistory& h, ContactForce& f) const override;
  double critical_time_step_s(const ContactScale& scale) const override;
  void set_normal_law(const HertzNormal* hertz) { hertz_ = hertz; }

 private:
  double rolling_friction_;
  double rolling_damping_;
  const HertzNormal* hertz_ = nullptr;
};

// The paper's rolling-coefficient slip rule (Eq. 16) in our reading [unverified]: the relative
// rotation loads a rolling spring of stiffness k_s R*^2 (the tangential stiffness of Eq. 16 on
// the lever R*), which slips when the moment reaches mu_rol R* |F_n|. No dashpot.
class RollingSlipEq16 final : public ContactPart {
 public:
  RollingSlipEq16(ElasticPair elastic, double rolling_friction)
      : elastic_(elastic), rolling_friction_(rolling_friction) {}
  std::string name() const override { return "rolling_eq16"; }
  ContactStage stage() const override { return ContactStage::rolling; }
  void apply(const ContactGeometry& c, ContactHistory& h, ContactForce& f) const override;
  double critical_time_step_s(const ContactScale& scale) const override;
  const ElasticPair& elastic() const { return elastic_; }
  double rolling_friction() const { return rolling_friction_; }

 private:
  ElasticPair elastic_;
  double rolling_friction_;
};

// The four parts of the paper's law are defined here, inline: ContactLaw calls them directly
// (not through the vtable) when they lead the law, so that the compiler can inline them.

inline void HertzNormal::apply(const ContactGeometry& c, ContactHistory&, ContactForce& f) const {
  if (c.overlap_m <= 0) return;
  // Hertz (1882): F = 4/3 E* sqrt(R*) d^{3/2}; contact radius a = sqrt(R* d).
  const double a = std::sqrt(c.radius_eff_m * c.overlap_m);
  const double elastic = 4.0 / 3.0 * elastic_.youngs_eff_Pa * a * c.overlap_m;
  f.elastic_normal_N += elastic;
  f.normal_N += elastic;
  f.contact_radius_m = a;
  f.normal_stiffness_N_m = 2.0 * elastic_.youngs_eff_Pa * a;  // dF/dd
}

inline void TsujiDamping::apply(const ContactGeometry& c, ContactHistory&, ContactForce& f) const {
  if (c.overlap_m <= 0) return;
  // LAMMPS pair granular (hertz/material + damping tsuji): eta_n = alpha sqrt(m* k), k = 4/3 E* a,
  // with alpha = sqrt(2) alpha(e): without the sqrt(2) (LAMMPS up to 2026, see lammps/lammps
  // PR #5113) the rebound restitution comes out above e (0.62 for e = 0.5); with it, e exactly
  // (tests/sim/contact_benchmarks/normal_impact_wall_e5.toml).
  const double a = f.contact_radius_m > 0 ? f.contact_radius_m : std::sqrt(c.radius_eff_m * c.overlap_m);
  // sqrt(m* 4/3 E* a) = sqrt(m*) sqrt(4/3 E*) sqrt(a): one square root per step.
  const double eta = alpha_ * stiffness_sqrt_ * c.mass_eff_sqrt * std::sqrt(a);
  f.normal_N += -eta * c.normal_velocity_m_s;
}

inline void MindlinTangential::apply(const ContactGeometry& c, ContactHistory& h, ContactForce& f) const {
  if (c.overlap_m <= 0) {
    h.tangential_force_N = 0;
    return;
  }
  // Mindlin (1949), incremental as in PFC's Hertz model: dF_t = -k_t dU_t, k_t = 8 G* a.
  const double k_t = 8.0 * elastic_.shear_eff_Pa * f.contact_radius_m;
  h.tangential_force_N -= k_t * c.tangential_velocity_m_s * c.time_step_s;
  f.tangential_N = h.tangential_force_N;
}

inline void CoulombFriction::apply(const ContactGeometry& c, ContactHistory& h, ContactForce& f) const {
  if (c.overlap_m <= 0) return;
  // Coulomb: |F_t| <= mu |F_n| (the paper's Eq. 15); the history is cut to the limit (PFC).
  // Written without branches on the sign or on sliding: both change from contact to contact at
  // random, and mispredicted branches here cost a tenth of a step.
  const double limit = friction_ * std::abs(f.normal_N);
  const bool sliding = std::abs(f.tangential_N) > limit;
  const double limited = std::copysign(limit, f.tangential_N);
  f.tangential_N = sliding ? limited : f.tangential_N;
  h.tangential_force_N = sliding ? limited : h.tangential_force_N;
  f.sliding = f.sliding || sliding;
}

}  // namespace rheo::sim
