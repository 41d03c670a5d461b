#pragma once
// A concealed effect in the simulated rig (`rheo dryrun --effect ID[:name=value,...]`): one piece
// of physics of the bed, the seal, the drive, the transducers, the bed's temperature or its
// moisture that the plant model (RigPlant) adds to what it records, through the real drivers and
// the simulated devices, into the store. The ids are those of
// ../shared/reference/physics-catalogue.md. Each effect is one file in plant/effects/, written
// from its source apart from the diagnosis's candidate models (diagnose/ is never included here).
// Every hook has a neutral default, so an effect overrides only what its mechanism touches.
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace rheo::plant {

// The bed and the rig as an effect sees them at one instant.
struct BedConditions {
  double cell_rpm = 0;         // the cell's actual speed (after the drive's slip)
  double gamma_dot_per_s = 0;  // nominal shear rate π D_m n / (60 δ) (Eq. 2)
  double sigma_Pa = 0;         // normal stress on the bed
  double bed_height_mm = 0;    // δ now
  double moisture_pct = 0;     // wet basis, now
  double moisture_at_fill_pct = 0;
  double temperature_C = 22;  // the bed now (plant thermal state)
  double ambient_C = 22;
  double time_s = 0;  // since the plant started
  double time_since_fill_s = 0;
  double particle_d_mm = 0.3;
  double particle_density_kg_m3 = 1450;
  bool plate_lifted = false;
};

// Zero offsets added to the load cells' readings (drift), N.
struct ForceOffsets {
  double Fn_N = 0, Ft_N = 0;
};

class Effect {
 public:
  virtual ~Effect() = default;
  // The shear rate the grains actually see (a shear band: γ̇ δ / w_b).
  virtual double shear_rate_per_s(const BedConditions& c) const { return c.gamma_dot_per_s; }
  // τ/σ of the bed with the effect, given the bed's own τ/σ at the rate the grains see.
  virtual double bed_ratio(const BedConditions&, double /*gamma_dot_true_per_s*/, double ratio) const { return ratio; }
  // Seal and bearing friction beyond the stated seal (plant::SealFriction), as tangential force, N.
  virtual double seal_Ft_N(const BedConditions&) const { return 0; }
  // True rated slip of the motor over its nameplate value (the drive compensates the nameplate's).
  virtual double motor_slip_factor() const { return 1; }
  // dX/dt of the bed's moisture, % per s (drying: negative).
  virtual double moisture_rate_pct_per_s(const BedConditions&) const { return 0; }
  // Advances the effect's own state over dt (a drift's random walk); `normal(k)` is a standard
  // normal draw that depends on the plant's seed, this step and k only.
  virtual void step(double /*dt_s*/, const BedConditions&, const std::function<double(int)>& /*normal*/) {}
  virtual ForceOffsets force_offsets() const { return {}; }
  // Extra standard deviation of the tangential force (stick-slip, vibration, slip at a wall), N.
  virtual double Ft_noise_sd_N(const BedConditions&) const { return 0; }
};

using EffectPtr = std::unique_ptr<Effect>;
// Every parameter of an effect by name, complete (the registry fills in the defaults).
using EffectValues = std::map<std::string, double>;

struct EffectParameter {
  std::string name;
  std::string unit;  // "" = dimensionless
  double min = 0, max = 0, default_value = 0;
  std::string meaning;
};

// One kind of effect: its id, its catalogue entry, its mechanism in a line, its parameters with
// their physical ranges and defaults, and how to build it from complete values.
struct EffectType {
  std::string id;
  std::string entry;  // physics-catalogue section, e.g. "C11"
  std::string summary;
  std::vector<EffectParameter> parameters;
  std::function<EffectPtr(const EffectValues&)> make;
};

// An effect as asked for: the id and every parameter's value.
struct EffectSpec {
  std::string id;
  EffectValues values;
};

}  // namespace rheo::plant
