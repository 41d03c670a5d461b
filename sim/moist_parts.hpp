#pragma once
// Contact parts of moist grains (docs/reference/physics-catalogue.md A1, A2, A3, A5): the pendular
// capillary bridge (Willett et al. 2000, rupture after Lian et al. 1993), squeeze and shear
// lubrication of the bridge liquid (Pitois et al. 2000; Goldman, Cox & Brenner 1967), a slip-rate
// dependent friction coefficient, and the softening of wet grains (Gordon-Taylor Tg(X), a Fermi
// drop of stiffness and friction with T - Tg). Each is registered by name in
// contact_registry.cpp and is only built when a material's extra-parts asks for it.
#include <cmath>
#include <string>

#include "sim/contact.hpp"
#include "sim/material.hpp"

namespace rheo::sim {

// The liquid of one bridge between two grains of harmonic-mean radius R_h = 2 R*, the radius of
// Willett et al. (2000) and of Derjaguin's approximation (for equal grains R_h is their radius;
// against a flat wall it is twice the grain's). Its volume is a fixed fraction of the sphere of
// radius R_h: V = f_V 4/3 pi R_h^3. With f_V = 0 in the material, f_V comes from the moisture,
// catalogue A1: V_b = 2 V_p (rho_s / rho_w) max(0, X - X_b) / Z_w, X = w / (1 - w) the dry-basis
// moisture of the wet-basis content w.
struct BridgeLiquid {
  double volume_fraction = 0;  // f_V = V / (4/3 pi R_h^3)
  double contact_angle_rad = 0;
  // The rupture gap of Lian et al. (1993), s_c = (1 + theta/2) V^{1/3}, in units of R_h.
  double rupture_per_radius() const {
    return (1.0 + 0.5 * contact_angle_rad) * std::cbrt(volume_fraction * 4.0 / 3.0 * M_PI);
  }
  double volume_m3(double radius_eff_m) const {
    const double rh = 2.0 * radius_eff_m;
    return volume_fraction * 4.0 / 3.0 * M_PI * rh * rh * rh;
  }
  double rupture_gap_m(double radius_eff_m) const { return rupture_per_radius() * 2.0 * radius_eff_m; }
};
// f_V of a material: its bridge-volume-fraction, or the one from its moisture (see above).
double bridge_volume_fraction(const Material& m);
BridgeLiquid bridge_liquid(const Material& m);

// Willett, Adams, Johnson & Seville (2000), Langmuir 16:9396, their closed-form approximation for
// a pendular bridge between equal spheres (used by Yade and MercuryDPM):
// F = 2 pi R_h Gamma cos(theta) / (1 + 2.1 s^ + 10 s^2), s^ = (s/2) sqrt(R_h / V). At contact
// F0 = 2 pi R_h Gamma cos(theta) = pi d Gamma cos(theta) for equal grains (catalogue A1). The
// bridge forms when the grains touch and breaks beyond s_c (hysteresis: one history slot says
// whether it stands); it acts across the gap, so its range is s_c. With a formation time tau_f
// the force grows as F (1 - exp(-t_c / tau_f)), t_c the bridge's own age (a second slot), after
// catalogue A1's rate-limited formation. Stage cohesion: the pull acts through the liquid, it is
// not part of the solid contact force that the friction limit reads. No critical time step:
// the force does not depend on the velocity and its stiffness dF/ds is far below Hertz's.
class CapillaryWillett final : public ContactPart {
 public:
  CapillaryWillett(BridgeLiquid liquid, double surface_tension_N_m, double formation_time_s);
  std::string name() const override { return "capillary_willett"; }
  ContactStage stage() const override { return ContactStage::cohesion; }
  void apply(const ContactGeometry& c, ContactHistory& h, ContactForce& f) const override;
  double range_m(double radius_eff_m) const override { return liquid_.rupture_gap_m(radius_eff_m); }
  int history_slots() const override { return 2; }
  void assign_history_slot(int first) override { slot_ = static_cast<std::size_t>(first); }
  // The force of a standing bridge at the gap s >= 0 (before the formation factor).
  double force_N(double radius_eff_m, double gap_m) const;
  double force_at_contact_N(double radius_eff_m) const { return force_N(radius_eff_m, 0); }

 private:
  BridgeLiquid liquid_;
  double force_per_radius_;       // 2 pi Gamma cos(theta), times R_h gives F0
  double inverse_sqrt_fraction_;  // 1 / sqrt(f_V 4/3 pi): sqrt(R_h / V) = that / R_h
  double rupture_per_radius_;
  double formation_time_s_;
  std::size_t slot_ = 0;
};

// Squeeze lubrication of the bridge liquid, Pitois, Moucheront & Chateau (2000), J. Colloid
// Interface Sci. 231:26, for a finite bridge (catalogue A2):
// F_vn = -6 pi eta R*^2 (v_n / h) [1 - 1/sqrt(1 + V/(pi R* h^2))]^2, h = max(gap, h_min),
// and the tangential term of Goldman, Cox & Brenner (1967) in its sphere-wall form with R*:
// F_vt = -6 pi eta R* v_t [(8/15) ln(R*/h) + 0.9588] (the bracket kept >= 0). Both act only while
// h < s_c of the bridge liquid (a cut-off, no history). Stage cohesion (through the liquid).
// Critical time step: the dashpot's m*/c at h_min on the lightest pair (explicit integration of
// a dashpot is stable for dt < 2 m/c).
class BridgeViscous final : public ContactPart {
 public:
  BridgeViscous(BridgeLiquid liquid, double viscosity_Pa_s, double min_gap_m);
  std::string name() const override { return "bridge_viscous"; }
  ContactStage stage() const override { return ContactStage::cohesion; }
  void apply(const ContactGeometry& c, ContactHistory& h, ContactForce& f) const override;
  double critical_time_step_s(const ContactScale& scale) const override;
  double range_m(double radius_eff_m) const override { return liquid_.rupture_gap_m(radius_eff_m); }
  double normal_coefficient_Ns_m(double radius_eff_m, double gap_m) const;
  double tangential_coefficient_Ns_m(double radius_eff_m, double gap_m) const;

 private:
  BridgeLiquid liquid_;
  double viscosity_Pa_s_;
  double min_gap_m_;
};

// Sliding friction that depends on the slip speed (catalogue A3; the exponential Stribeck-type
// law of Dieterich-Ruina's steady state and of the MathWorks friction blocks without their
// square): mu(v) = mu_d + (mu_s - mu_d) exp(-|v_t| / v_c). It sets the Coulomb limit itself and
// replaces the `coulomb` part (cut-back of the spring to the limit as in PFC).
class RateFriction final : public ContactPart {
 public:
  RateFriction(double mu_dynamic, double mu_static, double v_c_m_s)
      : mu_dynamic_(mu_dynamic), mu_static_(mu_static), v_c_m_s_(v_c_m_s) {}
  std::string name() const override { return "friction_rate"; }
  ContactStage stage() const override { return ContactStage::tangential; }
  std::string replaces() const override { return "coulomb"; }
  void apply(const ContactGeometry& c, ContactHistory& h, ContactForce& f) const override;
  double coefficient(double slip_speed_m_s) const {
    return mu_dynamic_ + (mu_static_ - mu_dynamic_) * std::exp(-std::abs(slip_speed_m_s) / v_c_m_s_);
  }

 private:
  double mu_dynamic_, mu_static_, v_c_m_s_;
};

// Softening of wet hygroscopic grains (catalogue A5). Gordon-Taylor glass transition of the
// moist solid, Tg = (w_s Tg_s + k w_w Tg_w) / (w_s + k w_w) with the wet-basis mass fractions, and
// a Fermi-type drop after Peleg: factor = r + (1 - r) / (1 + exp((T - Tg) / a_T)), r the rubbery
// to glassy ratio (of the stiffness, and of the friction). The material's G is the glassy one.
// Stage material: it multiplies G (hence Hertz, Tsuji, Mindlin and their time steps) and the
// friction coefficients (mu, mu_s) before the other parts are made, so that the paper's law keeps
// its inlined path.
class MoistureSoftening final : public ContactPart {
 public:
  explicit MoistureSoftening(const Material& m);
  std::string name() const override { return "softening"; }
  ContactStage stage() const override { return ContactStage::material; }
  void apply(const ContactGeometry&, ContactHistory&, ContactForce&) const override {}
  void adjust_material(Material& m) const override;
  double glass_transition_K() const { return glass_transition_K_; }
  double stiffness_factor() const { return stiffness_factor_; }
  double friction_factor() const { return friction_factor_; }

 private:
  double glass_transition_K_;
  double stiffness_factor_;
  double friction_factor_;
};

// Gordon-Taylor Tg of a material at its moisture (K).
double gordon_taylor_tg_K(const Material& m);

}  // namespace rheo::sim
