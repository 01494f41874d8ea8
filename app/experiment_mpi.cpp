#include "app/experiment_mpi.h"

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <unistd.h>

#include "rl/trainer.h"
#include "sim/io/atomic_file.h"

#ifdef SKYISLE_HAVE_MPI
// The C API only: OpenMPI's deprecated C++ bindings warn under -Wextra.
#define OMPI_SKIP_MPICXX 1
#define MPICH_SKIP_MPICXX 1
#include <mpi.h>
#endif

namespace skyisle::app {
namespace fs = std::filesystem;

bool launched_by_mpirun() {
  return std::getenv("OMPI_COMM_WORLD_SIZE") != nullptr || std::getenv("PMIX_RANK") != nullptr ||
         std::getenv("PMI_RANK") != nullptr;
}

#ifdef SKYISLE_HAVE_MPI

bool built_with_mpi() { return true; }

namespace {

void append_u64(std::string& buf, uint64_t v) { buf.append(reinterpret_cast<const char*>(&v), sizeof v); }

uint64_t take_u64(const std::string& buf, size_t& pos) {
  if (pos + sizeof(uint64_t) > buf.size()) throw std::runtime_error("truncated MPI message");
  uint64_t v;
  std::memcpy(&v, buf.data() + pos, sizeof v);
  pos += sizeof v;
  return v;
}

std::string read_all(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// The files of the runs this rank ran, relative to --out, checkpoints excluded
// (they stay on the node that trained; --resume there continues from them).
std::string pack_runs(const ExperimentOptions& o, const std::vector<JobOutcome>& outcomes) {
  std::string buf;
  for (const auto& oc : outcomes) {
    if (!oc.ran) continue;
    const fs::path dir = job_dir(o, oc.job);
    if (!fs::is_directory(dir)) continue;
    for (auto it = fs::recursive_directory_iterator(dir); it != fs::recursive_directory_iterator(); ++it) {
      if (it->is_directory() && it->path().filename() == "checkpoints") {
        it.disable_recursion_pending();
        continue;
      }
      if (!it->is_regular_file() || it->path().extension() == ".tmp") continue;
      const std::string rel = fs::relative(it->path(), o.out_dir).string();
      const std::string data = read_all(it->path());
      append_u64(buf, rel.size());
      buf += rel;
      append_u64(buf, data.size());
      buf += data;
    }
  }
  return buf;
}

void unpack_runs(const ExperimentOptions& o, const std::string& buf) {
  size_t pos = 0;
  while (pos < buf.size()) {
    const uint64_t n = take_u64(buf, pos);
    if (pos + n > buf.size()) throw std::runtime_error("truncated MPI message");
    const std::string rel = buf.substr(pos, n);
    pos += n;
    const uint64_t m = take_u64(buf, pos);
    if (pos + m > buf.size()) throw std::runtime_error("truncated MPI message");
    if (rel.empty() || rel.find("..") != std::string::npos || rel[0] == '/')
      throw std::runtime_error("gathered file with a bad path: " + rel);
    const fs::path dst = fs::path(o.out_dir) / rel;
    fs::create_directories(dst.parent_path());
    sim::write_file_atomic(dst, buf.substr(pos, m));
    pos += m;
  }
}

void bcast_string(std::string& s, int root) {
  uint64_t n = s.size();
  MPI_Bcast(&n, 1, MPI_UINT64_T, root, MPI_COMM_WORLD);
  s.resize(n);
  if (n) MPI_Bcast(s.data(), static_cast<int>(n), MPI_CHAR, root, MPI_COMM_WORLD);
}

}  // namespace

MpiRun run_experiment_mpi(const ExperimentPlan& plan, const ExperimentOptions& opts,
                          const std::function<std::string()>& precheck,
                          const std::function<void(const std::string&)>& log) {
  int inited = 0;
  MPI_Initialized(&inited);
  if (!inited) MPI_Init(nullptr, nullptr);
  MpiRun r;
  MPI_Comm_rank(MPI_COMM_WORLD, &r.rank);
  MPI_Comm_size(MPI_COMM_WORLD, &r.size);

  if (r.rank == 0 && precheck) r.error = precheck();
  bcast_string(r.error, 0);
  if (!r.error.empty()) return r;

  // Shared output folder? Rank 0 leaves a probe file; every rank looks for it.
  std::string probe;
  if (r.rank == 0) {
    fs::create_directories(fs::path(opts.out_dir) / "runs");
    probe = (fs::path(opts.out_dir) / (".mpi-probe-" + std::to_string(getpid()))).string();
    std::ofstream(probe) << "probe\n";
  }
  bcast_string(probe, 0);
  int sees = fs::exists(probe) ? 1 : 0, all = 0;
  MPI_Allreduce(&sees, &all, 1, MPI_INT, MPI_MIN, MPI_COMM_WORLD);
  r.shared = all == 1;
  MPI_Barrier(MPI_COMM_WORLD);
  if (r.rank == 0) fs::remove(probe);

  // Rank 0 decides which runs are unfinished (it holds every finished run's
  // results, shared or gathered) and everyone deals them out the same way.
  const auto jobs = expand_jobs(plan);
  std::string todo;
  if (r.rank == 0)
    for (size_t i = 0; i < jobs.size(); ++i)
      if (!job_finished(plan, opts, jobs[i])) append_u64(todo, i);
  bcast_string(todo, 0);
  std::vector<size_t> mine;
  size_t pos = 0;
  for (size_t k = 0; pos < todo.size(); ++k) {
    const size_t i = take_u64(todo, pos);
    if (static_cast<int>(k % static_cast<size_t>(r.size)) == r.rank) mine.push_back(i);
  }
  if (r.rank == 0 && log) {
    char buf[160];
    std::snprintf(buf, sizeof buf, "mpi: %d ranks, %zu of %zu runs to do, output folder %s", r.size,
                  todo.size() / sizeof(uint64_t), jobs.size(), r.shared ? "shared" : "per node (gathered to rank 0)");
    log(buf);
  }
  const std::string prefix = "rank " + std::to_string(r.rank) + ": ";
  auto outcomes = run_jobs(plan, opts, mine, [&](const std::string& s) { if (log) log(prefix + s); });
  int failed = 0;
  for (const auto& oc : outcomes) failed += (oc.ran && !oc.skipped && oc.exit_code != 0) ? 1 : 0;
  MPI_Reduce(&failed, &r.failed, 1, MPI_INT, MPI_SUM, 0, MPI_COMM_WORLD);

  if (!r.shared) {
    if (r.rank == 0) {
      for (int src = 1; src < r.size; ++src) {
        uint64_t n = 0;
        MPI_Recv(&n, 1, MPI_UINT64_T, src, 1, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
        std::string buf(n, '\0');
        // In pieces: MPI counts are int.
        for (uint64_t off = 0; off < n;) {
          const int piece = static_cast<int>(std::min<uint64_t>(n - off, 1u << 30));
          MPI_Recv(buf.data() + off, piece, MPI_CHAR, src, 2, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
          off += static_cast<uint64_t>(piece);
        }
        unpack_runs(opts, buf);
      }
    } else {
      std::string buf = pack_runs(opts, outcomes);
      uint64_t n = buf.size();
      MPI_Send(&n, 1, MPI_UINT64_T, 0, 1, MPI_COMM_WORLD);
      for (uint64_t off = 0; off < n;) {
        const int piece = static_cast<int>(std::min<uint64_t>(n - off, 1u << 30));
        MPI_Send(buf.data() + off, piece, MPI_CHAR, 0, 2, MPI_COMM_WORLD);
        off += static_cast<uint64_t>(piece);
      }
    }
  }
  MPI_Barrier(MPI_COMM_WORLD);
  return r;
}

void mpi_finalize() {
  int inited = 0, finalized = 0;
  MPI_Initialized(&inited);
  MPI_Finalized(&finalized);
  if (inited && !finalized) MPI_Finalize();
}

#else

bool built_with_mpi() { return false; }

MpiRun run_experiment_mpi(const ExperimentPlan&, const ExperimentOptions&, const std::function<std::string()>&,
                          const std::function<void(const std::string&)>&) {
  throw std::runtime_error("this skyisle was built without MPI (configure with -DSKYISLE_MPI=ON, docs/distributed.md)");
}

void mpi_finalize() {}

#endif

}  // namespace skyisle::app
