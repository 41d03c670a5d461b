#pragma once
// A contact law: named parts applied stage by stage (normal elastic, normal damping, tangential,
// rolling), in the order given within a stage. The step loop only ever calls evaluate().
#include <string>
#include <vector>

#include "sim/contact.hpp"
#include "sim/contact_parts.hpp"

namespace rheo::sim {

class ContactLaw {
 public:
  ContactLaw() = default;
  ContactLaw(ContactLaw&&) = default;
  ContactLaw& operator=(ContactLaw&&) = default;

  // Takes the part; parts of an earlier stage always run before those of a later one.
  void add(ContactPartPtr part);

  ContactForce evaluate(const ContactGeometry& contact, ContactHistory& history) const {
    ContactForce force;
    if (contact.overlap_m <= 0 && range_m_ <= 0) {
      history = ContactHistory{};
      return force;
    }
    std::size_t first = 0;
    if (direct_) {
      // The same parts in the same order as the loop below, called directly (inlined).
      hertz_->HertzNormal::apply(contact, history, force);
      tsuji_->TsujiDamping::apply(contact, history, force);
      mindlin_->MindlinTangential::apply(contact, history, force);
      coulomb_->CoulombFriction::apply(contact, history, force);
      first = 4;
    }
    for (std::size_t k = first; k < parts_.size(); ++k) parts_[k]->apply(contact, history, force);
    return force;
  }

  // True when the law is the paper's four parts and nothing else: the step then evaluates them as
  // one fused kernel over blocks of contacts (DemSystem), with these constants, operation for
  // operation as the parts' apply() (the same results bit for bit).
  bool paper_law_only() const { return direct_ && parts_.size() == 4; }
  // ... or those four and the paper's rolling rule (RollingSlipEq16) after them, the law of the
  // paper's Table 2 material: the same kernel with the rolling spring in it.
  bool paper_law_with_rolling_eq16() const;
  struct PaperLawConstants {
    double hertz_Pa;              // 4/3 E*
    double damping_sqrt_Pa;       // sqrt(2) alpha(e) sqrt(4/3 E*)
    double mindlin_Pa;            // 8 G*
    double friction;              // mu
    double rolling_Pa = 0;        // 8 G* of the rolling spring (paper_law_with_rolling_eq16)
    double rolling_friction = 0;  // mu_rol
  };
  PaperLawConstants paper_law_constants() const;
  // Whether any part uses ContactHistory::extra (the step copies those slots only then).
  bool uses_extra_history() const { return next_history_slot_ > 0; }

  // The smallest critical time step over the parts, and the part that sets it.
  double critical_time_step_s(const ContactScale& scale, std::string* limiting_part = nullptr) const;
  // The largest range beyond touching over the parts (0 for contact-only laws).
  double range_m(double radius_eff_m) const;
  bool has_range() const { return range_m_ > 0; }
  std::vector<std::string> part_names() const;
  const ContactPart* find(const std::string& name) const;

 private:
  void find_direct_parts();

  std::vector<ContactPartPtr> parts_;
  // Parts of stage `material`: kept for their names and time steps, never called per contact.
  std::vector<ContactPartPtr> material_parts_;
  // Set when the law starts with hertz, tsuji, mindlin, coulomb in this order (the paper's law,
  // whatever follows): the step calls those four without the vtable, the rest through it.
  bool direct_ = false;
  const HertzNormal* hertz_ = nullptr;
  const TsujiDamping* tsuji_ = nullptr;
  const MindlinTangential* mindlin_ = nullptr;
  const CoulombFriction* coulomb_ = nullptr;
  double range_m_ = 0;  // cached range at a unit radius, only tells whether any part has one
  int next_history_slot_ = 0;
};

}  // namespace rheo::sim
