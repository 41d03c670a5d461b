// RankSession on MPI. Messages (all point-to-point with rank 0):
//   worker -> 0, tag_ready:  empty, "give me a run" (the first message of every worker);
//   worker -> 0, tag_result: a finished run as JSON text, which also asks for the next run;
//   0 -> worker, tag_assign: one int64, the run's index in the plan, or -1 = stop.
// Nobody waits in a blocking call: OpenMPI's MPI_Recv, MPI_Barrier and MPI_Finalize spin, which
// would take a core from a DEM run (rank 0 runs its own on a second thread) or, at the end, from
// the last runs of the others. Rank 0 polls (MPI_Iprobe, then 20 ms of sleep when idle); a worker
// waits for its next run with MPI_Irecv + MPI_Test and 2 ms sleeps; every rank meets the others
// in an MPI_Ibarrier polled the same way before MPI_Finalize.
#include <mpi.h>

#include <chrono>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <thread>
#include <vector>

#include "sweep/ranks.hpp"

namespace rheo::sweep {
namespace {

constexpr int tag_ready = 1, tag_result = 2, tag_assign = 3;

// Waits for a request without spinning a core.
void wait_politely(MPI_Request& request, std::chrono::milliseconds nap) {
  int done = 0;
  while (true) {
    MPI_Test(&request, &done, MPI_STATUS_IGNORE);
    if (done) return;
    std::this_thread::sleep_for(nap);
  }
}

std::string result_text(const RunResult& r) {
  return nlohmann::json{
      {"index", r.index},   {"ok", r.ok},     {"result_json", r.result_json},          {"error", r.error},
      {"wall_s", r.wall_s}, {"rank", r.rank}, {"software_version", r.software_version}}
      .dump();
}

RunResult result_from_text(const std::string& text) {
  const auto j = nlohmann::json::parse(text);
  RunResult r;
  r.index = j.at("index").get<std::size_t>();
  r.ok = j.at("ok").get<bool>();
  r.result_json = j.at("result_json").get<std::string>();
  r.error = j.at("error").get<std::string>();
  r.wall_s = j.at("wall_s").get<double>();
  r.rank = j.at("rank").get<int>();
  r.software_version = j.at("software_version").get<std::string>();
  return r;
}

class MpiPeers : public Peers {
 public:
  explicit MpiPeers(int size) : size_(size) {}
  int count() const override { return size_ - 1; }
  std::optional<Message> poll() override {
    int waiting = 0;
    MPI_Status status;
    MPI_Iprobe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &waiting, &status);
    if (!waiting) return std::nullopt;
    int bytes = 0;
    MPI_Get_count(&status, MPI_CHAR, &bytes);
    std::string text(static_cast<std::size_t>(bytes), '\0');
    MPI_Recv(text.data(), bytes, MPI_CHAR, status.MPI_SOURCE, status.MPI_TAG, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    Message m;
    m.rank = status.MPI_SOURCE;
    if (status.MPI_TAG == tag_result) m.finished = result_from_text(text);
    return m;
  }
  void assign(int rank, std::optional<std::size_t> run) override {
    std::int64_t index = run ? static_cast<std::int64_t>(*run) : -1;
    MPI_Send(&index, 1, MPI_INT64_T, rank, tag_assign, MPI_COMM_WORLD);
  }

 private:
  int size_;
};

}  // namespace

bool built_with_mpi() { return true; }

RankSession::RankSession() {
  if (!started_by_mpi_launcher()) return;  // a plain start: no MPI_Init, one rank
  int provided = 0;
  MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
  initialised_ = true;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
}

RankSession::~RankSession() {
  if (!initialised_) return;
  MPI_Request everyone_here;
  MPI_Ibarrier(MPI_COMM_WORLD, &everyone_here);
  wait_politely(everyone_here, std::chrono::milliseconds(20));
  MPI_Finalize();
}

bool RankSession::all_ok(bool mine) const {
  if (!initialised_) return mine;
  int in = mine ? 1 : 0, out = 0;
  MPI_Allreduce(&in, &out, 1, MPI_INT, MPI_MIN, MPI_COMM_WORLD);
  return out == 1;
}

std::string RankSession::broadcast(const std::string& text_on_root) const {
  if (!initialised_) return text_on_root;
  std::int64_t size = rank_ == 0 ? static_cast<std::int64_t>(text_on_root.size()) : 0;
  MPI_Bcast(&size, 1, MPI_INT64_T, 0, MPI_COMM_WORLD);
  std::string text = rank_ == 0 ? text_on_root : std::string(static_cast<std::size_t>(size), '\0');
  MPI_Bcast(text.data(), static_cast<int>(size), MPI_CHAR, 0, MPI_COMM_WORLD);
  return text;
}

void RankSession::abort(int exit_code) const {
  if (initialised_) MPI_Abort(MPI_COMM_WORLD, exit_code);
  // After MPI_Abort the process ends; no thread of ours outlives it.
  std::exit(exit_code);  // NOLINT(concurrency-mt-unsafe)
}

std::unique_ptr<Peers> RankSession::peers() const {
  if (!initialised_ || size_ <= 1 || rank_ != 0) return nullptr;
  return std::make_unique<MpiPeers>(size_);
}

void RankSession::serve(const Plan& plan, const Provenance& provenance) const {
  if (!initialised_ || rank_ == 0) return;
  MPI_Send(nullptr, 0, MPI_CHAR, 0, tag_ready, MPI_COMM_WORLD);
  while (true) {
    std::int64_t index = -1;
    MPI_Request assignment;
    MPI_Irecv(&index, 1, MPI_INT64_T, 0, tag_assign, MPI_COMM_WORLD, &assignment);
    wait_politely(assignment, std::chrono::milliseconds(2));
    if (index < 0 || static_cast<std::size_t>(index) >= plan.runs.size()) return;
    const auto text = result_text(execute_run(plan, plan.runs[static_cast<std::size_t>(index)], provenance, rank_));
    MPI_Request sent;
    MPI_Isend(text.data(), static_cast<int>(text.size()), MPI_CHAR, 0, tag_result, MPI_COMM_WORLD, &sent);
    wait_politely(sent, std::chrono::milliseconds(2));
  }
}

}  // namespace rheo::sweep
