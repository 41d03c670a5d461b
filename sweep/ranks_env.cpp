// The launcher's environment, read in every build: a rheo without MPI must notice that mpirun
// started several copies of it (each would run the whole sweep) and refuse.
#include <cstdlib>
#include <string>

#include "sweep/ranks.hpp"

namespace rheo::sweep {

int launcher_world_size() {
  // OpenMPI's mpirun, then PMI/PMIx launchers (MPICH's hydra, Slurm's srun --mpi=pmi2|pmix).
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_SIZE", "MPI_LOCALNRANKS"}) {
    if (const char* value = std::getenv(name)) {
      try {
        const int size = std::stoi(value);
        if (size >= 1) return size;
      } catch (const std::exception&) {
      }
    }
  }
  // PMIx announces a rank but not always a size: a rank above 0 means there are several.
  if (const char* rank = std::getenv("PMIX_RANK")) {
    try {
      if (std::stoi(rank) > 0) return std::stoi(rank) + 1;
    } catch (const std::exception&) {
    }
  }
  return 1;
}

bool started_by_mpi_launcher() {
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMI_RANK", "PMIX_RANK"})
    if (std::getenv(name) != nullptr) return true;
  return false;
}

}  // namespace rheo::sweep
