#include "sim/contact_law.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace rheo::sim {

void ContactLaw::add(ContactPartPtr part) {
  const int slots = part->history_slots();
  if (slots > 0) {
    if (next_history_slot_ + slots > static_cast<int>(ContactHistory{}.extra.size()))
      throw std::logic_error("contact law: part '" + part->name() +
                             "' needs more history slots than ContactHistory has");
    part->assign_history_slot(next_history_slot_);
    next_history_slot_ += slots;
  }
  range_m_ = std::max(range_m_, part->range_m(1.0));
  const auto stage = part->stage();
  if (stage == ContactStage::material) {
    material_parts_.push_back(std::move(part));
    return;
  }
  const auto after =
      std::find_if(parts_.begin(), parts_.end(), [stage](const ContactPartPtr& p) { return p->stage() > stage; });
  parts_.insert(after, std::move(part));
  find_direct_parts();
}

void ContactLaw::find_direct_parts() {
  direct_ = false;
  if (parts_.size() < 4) return;
  hertz_ = dynamic_cast<const HertzNormal*>(parts_[0].get());
  tsuji_ = dynamic_cast<const TsujiDamping*>(parts_[1].get());
  mindlin_ = dynamic_cast<const MindlinTangential*>(parts_[2].get());
  coulomb_ = dynamic_cast<const CoulombFriction*>(parts_[3].get());
  direct_ = hertz_ != nullptr && tsuji_ != nullptr && mindlin_ != nullptr && coulomb_ != nullptr;
}

bool ContactLaw::paper_law_with_rolling_eq16() const {
  return direct_ && parts_.size() == 5 && dynamic_cast<const RollingSlipEq16*>(parts_[4].get()) != nullptr;
}

ContactLaw::PaperLawConstants ContactLaw::paper_law_constants() const {
  if (!direct_) throw std::logic_error("contact law: not the paper's four parts");
  // The same products as HertzNormal, TsujiDamping and MindlinTangential form in apply().
  PaperLawConstants c{4.0 / 3.0 * hertz_->elastic().youngs_eff_Pa, tsuji_->alpha() * tsuji_->stiffness_sqrt(),
                      8.0 * mindlin_->elastic().shear_eff_Pa, coulomb_->friction()};
  if (paper_law_with_rolling_eq16()) {
    // ... and RollingSlipEq16's first product, 8 G* (its own elastic pair).
    const auto* rolling = dynamic_cast<const RollingSlipEq16*>(parts_[4].get());
    c.rolling_Pa = 8.0 * rolling->elastic().shear_eff_Pa;
    c.rolling_friction = rolling->rolling_friction();
  }
  return c;
}

double ContactLaw::critical_time_step_s(const ContactScale& scale, std::string* limiting_part) const {
  double step = std::numeric_limits<double>::infinity();
  for (const auto* list : {&material_parts_, &parts_}) {
    for (const auto& part : *list) {
      const double s = part->critical_time_step_s(scale);
      if (s < step) {
        step = s;
        if (limiting_part != nullptr) *limiting_part = part->name();
      }
    }
  }
  return step;
}

double ContactLaw::range_m(double radius_eff_m) const {
  double range = 0;
  for (const auto& part : material_parts_) range = std::max(range, part->range_m(radius_eff_m));
  for (const auto& part : parts_) range = std::max(range, part->range_m(radius_eff_m));
  return range;
}

std::vector<std::string> ContactLaw::part_names() const {
  std::vector<std::string> names;
  for (const auto& part : material_parts_) names.push_back(part->name());
  for (const auto& part : parts_) names.push_back(part->name());
  return names;
}

const ContactPart* ContactLaw::find(const std::string& name) const {
  for (const auto* list : {&material_parts_, &parts_})
    for (const auto& part : *list)
      if (part->name() == name) return part.get();
  return nullptr;
}

}  // namespace rheo::sim
