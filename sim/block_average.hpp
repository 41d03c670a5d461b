#pragma once
// Standard error of the mean of a serially correlated series by blocking (Flyvbjerg & Petersen
// 1989, J. Chem. Phys. 91:461): average neighbouring pairs again and again; the naive standard
// error of the block means rises with the block size B and levels off once blocks are longer than
// the correlation time. The level is chosen automatically as the smallest B with
// B^3 > 2 n (SE(B)/SE(1))^4 (Lee, Conduit, Nemec, Lopez Rios & Drummond 2011, PRE 83:066706,
// Eq. 14; Wolff 2004, Comput. Phys. Commun. 156:143, Eq. 47: the block size at which the bias of
// the blocked estimate, ~ n_corr / B, is no larger than its own statistical error), among the
// levels that keep at least `min_blocks` blocks. Batch means need ~10 or more; we default to 16
// (the SE of an SE from m blocks is ~ SE / sqrt(2 (m - 1)): 18 % at 16, 24 % at 10), because with
// 10 a downward fluctuation of the top level's SE makes the criterion pass too easily, and a run
// that stops on its SE (--target-se) would then stop on luck (seen on the 160-grain strip: 0.018
// with no plateau at strain 1.51, 0.010 "at a plateau" of 10 blocks at 1.61).
#include <cstddef>
#include <vector>

namespace rheo::sim {

struct BlockLevel {
  std::size_t block_size = 1;  // samples per block, 2^k
  std::size_t blocks = 0;      // complete blocks at this level (a trailing remainder is dropped)
  double se = 0;               // sqrt(s^2 / blocks), s^2 the unbiased variance of the block means
};

struct BlockAverage {
  double mean = 0;  // of all samples
  double se = 0;    // standard error of the mean at the chosen level
  std::size_t samples = 0;
  std::size_t block_size = 1;  // samples per block at the chosen level
  std::size_t blocks = 0;      // the effective number of independent blocks
  // True when the Lee et al. criterion holds at a level with >= min_blocks blocks; false means
  // the series is too short for its correlation time and `se` (taken at the largest block size
  // that keeps min_blocks) is probably an underestimate.
  bool plateau = false;
  std::vector<BlockLevel> levels;  // every level with at least 2 blocks, for diagnostics
  // The SE at the chosen level or the one below, whichever is larger: a guard against a chosen
  // level whose SE fluctuated low (for positively correlated data the true SE rises with B).
  double se_guarded() const;
};

// Needs at least 2 samples for a finite se (fewer give se = NaN, blocks = 0).
BlockAverage block_average(const std::vector<double>& series, std::size_t min_blocks = 16);

// The ratio of means R = mean(num) / mean(den) (tau/sigma of a wall) and its standard error by
// linearisation (the delta method): R - R_true ~ mean(z) with z_i = (num_i - R den_i) / mean(den),
// a series that is blocked like any other (e.g. Cochran 1977, Sampling Techniques, ch. 6, for
// independent samples). `mean` is R; levels, blocks and plateau are those of z.
BlockAverage block_average_ratio(const std::vector<double>& num, const std::vector<double>& den,
                                 std::size_t min_blocks = 16);

}  // namespace rheo::sim
