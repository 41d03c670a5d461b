#pragma once
// The processes of a sweep started by mpirun (or srun): rank 0 owns the store and hands out runs,
// every rank runs them (docs/sweep.md, "Beyond one machine"). Without MPI at build time, or when
// not started by an MPI launcher, there is one rank and every call here is a no-op.
#include <memory>
#include <string>

#include "sweep/runner.hpp"

namespace rheo::sweep {

// Whether this rheo was built with MPI (CMake option RHEO_MPI and an MPI found).
bool built_with_mpi();
// Whether an MPI launcher started this process (its environment: OMPI_COMM_WORLD_SIZE,
// PMI_SIZE, PMIX_RANK, ...), and the world size it announces (at least; 1 when none).
bool started_by_mpi_launcher();
int launcher_world_size();

// MPI_Init on construction when started by a launcher, even with one process, (and built with MPI), MPI_Finalize on
// destruction. Only the main thread talks to MPI (MPI_THREAD_FUNNELED).
class RankSession {
 public:
  RankSession();
  ~RankSession();
  RankSession(const RankSession&) = delete;
  RankSession& operator=(const RankSession&) = delete;
  int rank() const { return rank_; }
  int size() const { return size_; }
  bool distributed() const { return size_ > 1; }

  // Collective: true when every rank passes true.
  bool all_ok(bool mine) const;
  // Collective: rank 0's text on every rank.
  std::string broadcast(const std::string& text_on_root) const;
  // Ends every rank at once (MPI_Abort), after an error on one of them.
  [[noreturn]] void abort(int exit_code) const;

  // Rank 0: the other ranks. Workers: serve runs until rank 0 says stop.
  std::unique_ptr<Peers> peers() const;
  void serve(const Plan& plan, const Provenance& provenance) const;

 private:
  bool initialised_ = false;
  int rank_ = 0, size_ = 1;
};

}  // namespace rheo::sweep
