#pragma once
// The parameters of a simulated shear test, in one place: the grains' material, the cell, the
// contact law, and the shear protocol. Defaults are the paper's Table 2 where it gives them
// (Opalinski et al. 2016; docs/reference/opalinski-2016.md); the others are marked [unverified] and documented in
// docs/dem.md. Every value can come from a TOML material file or the command line.
#include <cstdint>
#include <string>
#include <vector>

#include "sim/simd.hpp"

namespace rheo::sim {

struct Material {
  double density_kg_m3 = 1550;       // Table 2
  double shear_modulus_Pa = 5.09e9;  // Table 2
  double poisson = 0.2;              // Table 2
  double friction = 0.5;             // mu, sliding [unverified: not in our copy of Table 2]
  double rolling_friction = 0.05;    // mu_rol [unverified]
  // "eq16" (the paper's slip rule), "ai_a", "ai_c" (Ai et al. 2011) or "none".
  std::string rolling_model = "eq16";
  double rolling_damping = 0.3;  // eta_r of Ai type C
  double local_damping = 0.0;    // C of PFC local damping (Eq. 18); 0 = off
  double restitution = 0.5;      // e, viscous normal damping as LAMMPS `damping tsuji`; 1 = off
  // Extra contact parts by registered name, appended to the ones above (new physics).
  std::vector<std::string> extra_parts;

  // Moist grains (sim/moist_parts.hpp; docs/reference/physics-catalogue.md A1-A5). Read only by the
  // parts that are asked for in extra_parts; the defaults are water on starchy grains.
  double moisture_pct = 0;             // wet basis, % w/w (kg water per 100 kg moist grain)
  double bound_water_pct = 0;          // X_b, dry basis (g per 100 g dry solid): not in bridges
  double wet_contacts = 4;             // Z_w, bridges sharing a grain's free water (2D: 3-4)
  double liquid_density_kg_m3 = 1000;  // rho_w
  // V_b / V_ref of one bridge; 0 = from the moisture (catalogue A1). V_ref = 4/3 pi R_h^3.
  double bridge_volume_fraction = 0;
  double surface_tension_N_m = 0.072;       // Gamma, water at 20-25 C
  double contact_angle_deg = 40;            // theta, 20-60 deg on starch or gluten (catalogue A1)
  double formation_time_s = 0;              // tau_f of rate-limited bridge formation; 0 = instant
  double viscosity_Pa_s = 1e-3;             // eta of the bridge liquid (water)
  double lubrication_min_gap_m = 1e-7;      // h_min, roughness cut-off of squeeze lubrication
  double friction_mu_static = 0.5;          // mu_s of friction_rate (mu is its dynamic mu_d)
  double friction_v_c_m_s = 0.01;           // v_c of friction_rate
  double softening_temperature_K = 293.15;  // T of the grains
  double tg_solid_K = 410.6;                // Gordon-Taylor T_g,s (gluten 397-418 K)
  double tg_water_K = 136;                  // T_g,w
  double gordon_taylor_k = 4.3;             // k (Tg = 30 C at 13 % moisture, Fujio & Lim 1989)
  double softening_width_K = 10;            // a_T of the Fermi drop (5-15 K)
  double stiffness_ratio_rubbery = 0.1;     // E_r / E_g: the stiffness far above Tg
  double friction_ratio_rubbery = 0.5;      // mu_r / mu_g far above Tg [unverified: no source, fit it]
};

// Geometry of the periodic strip and the grains (Table 2). 2D convention: every disk is a slice
// of out-of-plane thickness `thickness_mm` (one mean diameter by default): its mass is
// rho pi r^2 t, its moment of inertia m r^2 / 2, and a wall force F over the strip length L is
// the stress F / (L t). The contact force is the Hertz law of spheres of the same radius.
struct Cell {
  int particles = 4000;             // flowing grains (walls come on top)
  double diameter_min_mm = 0.16;    // Table 2
  double diameter_max_mm = 0.20;    // Table 2
  double diameter_mean_mm = 0.18;   // normal distribution truncated to [min, max]
  double diameter_sd_mm = 0.01;     // [unverified]: Table 2 gives the range only
  double thickness_mm = 0.18;       // out-of-plane thickness of every disk
  double strip_length_mm = 0;       // 0: one tenth of the annulus, pi d_mean / 10 of the profile
  double normal_stress_Pa = 8000;   // servo target on the lid
  double min_layer_diameters = 20;  // the settled layer must be at least this thick
  double gravity_m_s2 = 9.81;
  double lid_mass_factor = 0.5;  // lid mass as a fraction of the bed's mass
};

// Numerical parameters of the engine.
struct Numerics {
  double stiffness_scale = 1.0;        // G used = G * scale (speed); kappa is reported for every run
  double kappa_min = 1000;             // rigid limit: kappa below this is refused without `force`
  bool force = false;                  // accept kappa < kappa_min (with a warning)
  double time_step_fraction = 0.25;    // dt = fraction * min over parts of their critical step
  double force_scale = 10;             // largest contact force expected = force_scale * sigma d t
  double skin_fraction = 0.1;          // Verlet skin, fraction of the mean diameter
  double max_overlap_fraction = 0.05;  // blow-up: overlap beyond this fraction of the smaller radius
  std::uint64_t seed = 1;
  int threads = 1;
  Simd simd = Simd::automatic;  // the contact kernel's instruction set (the same results at every level)
};

// The shear test: preparation, then each rate until steady.
struct Protocol {
  double settle_time_s = 0.004;       // gravity settling, with settle_gravity_factor * g
  double settle_gravity_factor = 50;  // faster settling; the real g is restored afterwards
  double compaction_time_s = 0.003;   // lid servo on, no shear
  double transient_strain = 0.2;      // shear strain dropped after each rate change
  // How the bed enters a new rate. "rescale": at every rate after the first the flowing grains'
  // velocities and spins are multiplied by new / previous wall speed, so the bed starts near its
  // new momentum; "none": the wall alone drives it, and the bed's momentum relaxes over a strain
  // that grows as (h/d)^2 I (docs/dem.md, "Spin-up").
  std::string spin_up = "rescale";
  // A record whose walls' mean shear stresses differ by more than balance_tolerance of the lid's
  // (and by more than 3 blocked SE) is the bed still spinning up: it is dropped as transient and
  // recorded again, while the strain so dropped stays below max_spin_up_strain (0 = never).
  double balance_tolerance = 0.02;
  double max_spin_up_strain = 10;
  double sample_strain = 0.02;             // one value of the steady-state criterion per this strain
  int steady_count = 10;                   // the paper: ten successive values ...
  double steady_tolerance = 0.01;          // ... within 1 % (of the running mean of tau/sigma)
  double max_strain = 1.5;                 // give up (point marked not steady) after this strain
  double profile_interval_strain = 0.005;  // velocity-profile snapshot spacing
  // Continue a rate until the relative standard error of tau/sigma is below this (and the steady
  // criterion holds), up to max_strain; 0 = off (the paper's rule alone). Checked every sample.
  double target_se = 0;
  // The lid's per-step forces are averaged over bins of this strain for the blocking estimate:
  // fine enough that the bins are correlated (the estimator needs levels below the correlation
  // strain), coarse enough to store (2000 bins per unit strain).
  double se_bin_strain = 0.0005;
};

struct SimulationConfig {
  Material material;
  Cell cell;
  Numerics numerics;
  Protocol protocol;
};

// kappa = (E / ((1 - nu^2) sigma))^{2/3}, the stiffness number of Hertzian grains under sigma
// (Agnolin & Roux 2007, PRE 76:061302; da Cruz et al. 2005 for the linear analogue k_n/(P d)):
// overlaps are ~ d / kappa. Of the softened grains when the material has a `softening` part.
double stiffness_number(const Material& m, const Numerics& n, double normal_stress_Pa);
// The stiffness scale giving a wanted kappa.
double stiffness_scale_for_kappa(const Material& m, double kappa, double normal_stress_Pa);

// Refuses unphysical or inconsistent parameters before any work; `source` names where they came
// from (file or "command line"). Throws rheo::InputError naming the field and what was expected.
void validate(const SimulationConfig& config, const std::string& source);

// Estimated settled layer height (mm) of `cell.particles` grains over the strip, at a packing
// fraction of 0.84 (dense random packing of polydisperse disks).
double estimated_layer_height_mm(const Cell& cell);

}  // namespace rheo::sim
