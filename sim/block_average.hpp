#pragma once
// Standard error of the mean of a serially correlated series by blocking (Flyvbjerg & Petersen
// 1989, J. Chem. Phys. 91:461): average neighbouring pairs again and again; the naive standard
// error of the block means rises with the block size B and levels off once blocks are longer than
// the correlation time. The level is chosen automatically as the smallest B with
// B^3 > 2 n (SE(B)/SE(1))^4 (Lee, Conduit, Nemec, Lopez Rios & Drummond 2011, PRE 83:066706,
// Eq. 14; Wolff 2004, Comput. Phys. Commun. 156:143, Eq. 47: the block size at which the bias of
// the blocked estimate, ~ n_corr / B, is no larger than its own statistical error), among the
// levels that keep at least `min_blocks` blocks (batch means need ~10 or more to be usable).
#include <cstddef>
#include <vector>

namespace rheo::sim {

struct BlockLevel {
  std::size_t block_size = 1;  // samples per block, 2^k
  std::size_t blocks = 0;      // complete blocks at this level (a trailing remainder is dropped)
  double se = 0;               // sqrt(s^2 / blocks), s^2 the unbiased variance of the block means
};

struct BlockAverage {
  double mean = 0;                // of all samples
  double se = 0;                  // standard error of the mean at the chosen level
  std::size_t samples = 0;
  std::size_t block_size = 1;     // samples per block at the chosen level
  std::size_t blocks = 0;         // the effective number of independent blocks
  // True when the Lee et al. criterion holds at a level with >= min_blocks blocks; false means
  // the series is too short for its correlation time and `se` (taken at the largest block size
  // that keeps min_blocks) is probably an underestimate.
  bool plateau = false;
  std::vector<BlockLevel> levels;  // every level with at least 2 blocks, for diagnostics
};

// Needs at least 2 samples for a finite se (fewer give se = NaN, blocks = 0).
BlockAverage block_average(const std::vector<double>& series, std::size_t min_blocks = 10);

}  // namespace rheo::sim
