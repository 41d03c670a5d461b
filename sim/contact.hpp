#pragma once
// The interface of a contact law made of small named parts (after LAMMPS's pair granular
// sub-models and MercuryDPM's species): each part adds its share of the force or moment of one
// contact, in a fixed order of stages, and states the critical time step it needs. New physics
// (capillary bridges, lubrication, rate-dependent friction) is a new part; the step loop does not
// change.
#include <array>
#include <limits>
#include <memory>
#include <string>

namespace rheo::sim {

struct Material;

// Everything a part may read about one contact between particles i and j, evaluated at the
// current positions and (half-step) velocities. Sign conventions: n points from j to i, t is n
// turned +90 degrees; forces are those acting on i (j gets the opposite); the moments are about
// the out-of-plane axis.
struct ContactGeometry {
  double overlap_m = 0;                // r_i + r_j - distance; < 0 is a gap (parts with a range see it)
  double radius_eff_m = 0;             // R* = r_i r_j / (r_i + r_j)
  double mass_eff_kg = 0;              // m* = m_i m_j / (m_i + m_j)
  double mass_eff_sqrt = 0;            // sqrt(m*), kept per pair: damping parts need it every step
  double rolling_inertia_kgm2 = 0;     // I_r = [1/(I_i + m_i r_i^2) + 1/(I_j + m_j r_j^2)]^-1 (Ai et al. 2011)
  double normal_velocity_m_s = 0;      // (v_i - v_j) . n; < 0 while approaching
  double tangential_velocity_m_s = 0;  // slip speed of i's surface over j's along t
  double relative_spin_rad_s = 0;      // omega_i - omega_j
  double time_step_s = 0;
};

// Per-contact state carried from step to step while the pair stays in the neighbour list; reset
// to zero when the particles separate beyond every part's range.
struct ContactHistory {
  double tangential_force_N = 0;  // Mindlin spring, stored as a force (incremental, as PFC)
  double rolling_moment_Nm = 0;   // rolling spring (Ai type C, the paper's Eq. 16 rule)
  std::array<double, 4> extra{};  // slots handed out to extension parts by ContactLaw
};

// What the parts build up, stage by stage. A later stage reads what the earlier ones wrote:
// Mindlin's stiffness reads the contact radius, Coulomb and rolling limits read |F_n|.
struct ContactForce {
  double elastic_normal_N = 0;      // repulsive > 0
  double normal_N = 0;              // elastic + damping + cohesion; repulsive > 0
  double contact_radius_m = 0;      // a = sqrt(R* overlap) for Hertz
  double normal_stiffness_N_m = 0;  // tangent stiffness dF/d(overlap), for rolling springs
  double tangential_N = 0;          // along t, on i
  double rolling_moment_Nm = 0;     // on i (j gets the opposite)
  bool sliding = false;             // Coulomb limit reached in this step
};

// Scales of the packing that bound the stiffest, lightest contact: what a part needs to state
// its critical time step.
struct ContactScale {
  double mass_eff_min_kg = 0;
  double radius_eff_max_m = 0;
  double rolling_inertia_min_kgm2 = 0;
  double force_max_N = 0;  // the largest contact force expected (a multiple of sigma d t)
};

// `material`: the part changes the constants the other parts are built from (softening of wet
// grains) and is not called per contact. `cohesion`: forces that act through a liquid bridge, not
// at the solid contact; they run last, so the friction and rolling limits (which read |F_n| of the
// solid contact) do not see them.
enum class ContactStage {
  material = -1,
  normal_elastic = 0,
  normal_damping = 1,
  tangential = 2,
  rolling = 3,
  cohesion = 4
};

class ContactPart {
 public:
  virtual ~ContactPart() = default;
  virtual std::string name() const = 0;
  virtual ContactStage stage() const = 0;
  virtual void apply(const ContactGeometry& contact, ContactHistory& history, ContactForce& force) const = 0;
  // 1/omega of the stiffest oscillation this part adds, in seconds; infinity if it adds none.
  virtual double critical_time_step_s(const ContactScale& /*scale*/) const {
    return std::numeric_limits<double>::infinity();
  }
  // How far beyond touching (a gap, in metres) the part still acts; 0 for contact-only parts.
  virtual double range_m(double /*radius_eff_m*/) const { return 0; }
  // Number of ContactHistory::extra slots the part needs; ContactLaw assigns the first index.
  virtual int history_slots() const { return 0; }
  virtual void assign_history_slot(int /*first*/) {}
  // A part of stage `material` changes the material here, before the other parts are made.
  virtual void adjust_material(Material& /*material*/) const {}
  // The name of a built-in part this one takes the place of ("coulomb" for a friction law that
  // sets its own limit), or empty.
  virtual std::string replaces() const { return {}; }
};

using ContactPartPtr = std::unique_ptr<ContactPart>;

}  // namespace rheo::sim
