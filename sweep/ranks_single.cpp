// RankSession of a rheo built without MPI: one rank.
#include <cstdlib>
#include <stdexcept>

#include "sweep/ranks.hpp"

namespace rheo::sweep {

bool built_with_mpi() { return false; }

RankSession::RankSession() {
  if (launcher_world_size() > 1)
    throw std::runtime_error(
        "this rheo was built without MPI, but an MPI launcher started it with several processes: each would run "
        "the whole sweep. Rebuild with libopenmpi-dev installed (cmake -DRHEO_MPI=ON), or run one process");
}
RankSession::~RankSession() = default;
bool RankSession::all_ok(bool mine) const { return mine; }
std::string RankSession::broadcast(const std::string& text_on_root) const { return text_on_root; }
void RankSession::abort(int exit_code) const { std::exit(exit_code); }
std::unique_ptr<Peers> RankSession::peers() const { return nullptr; }
void RankSession::serve(const Plan&, const Provenance&) const {}

}  // namespace rheo::sweep
