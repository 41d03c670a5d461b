#pragma once
// What the tares say about the load cell's zero. A fill's tares (plate lifted, one per speed)
// read the seal and the zero; the seal's friction at a speed is the same from fill to fill, so
// the tares of two fills at the same speeds differ by how far the zero moved between them. That
// bounds how fast a zero drift can be (catalogue C15: "zero before and after").
#include <optional>

#include "diagnose/data.hpp"

namespace rheo::diagnose {

struct ZeroShift {
  double rate_bound_N_per_h = 0;  // the fastest zero drift the tares allow, over all pairs of fills
  int fill_pairs = 0;             // pairs of consecutive fills of one log with two or more common tare speeds
};

// Nothing when no log has two fills with their own tares at two or more common speeds.
std::optional<ZeroShift> zero_shift_between_fills(const VisitColumns& v);

}  // namespace rheo::diagnose
