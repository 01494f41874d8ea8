// app/experiment_mpi.h — `mpirun -np N [--hostfile H] skyisle experiment PLAN ...`
// (docs/distributed.md): the plan's unfinished runs are dealt round-robin over the
// ranks, each rank runs its share --jobs at a time (app/experiment_runner.h), and
// rank 0 ends up with every run's results: read directly when the output folder is
// one shared path (checked at start with a probe file), otherwise gathered — every
// rank sends its runs' files except checkpoints to rank 0, which writes them under
// the same --out. Rank 0 then writes the report. A rank that dies takes the job
// down (mpirun's default); each run loses at most what it did since its last
// checkpoint, and relaunching with --resume finishes the plan.
#pragma once
#include <functional>
#include <string>

#include "app/experiment_runner.h"

namespace skyisle::app {

// True when this process was started by mpirun (OpenMPI/PMIx environment).
bool launched_by_mpirun();
// True when this executable was built with MPI (SKYISLE_MPI).
bool built_with_mpi();

struct MpiRun {
  int rank = 0, size = 1;
  bool shared = true;       // one output folder seen by every rank
  int failed = 0;           // failed runs over all ranks (rank 0 only)
  std::string error;        // precheck refusal (every rank)
};

// Initialises MPI (finalised by mpi_finalize or at exit), runs `precheck` on rank
// 0 (a non-empty string refuses the run on every rank), then runs and gathers
// the plan. Returns on every rank.
MpiRun run_experiment_mpi(const ExperimentPlan& plan, const ExperimentOptions& opts,
                          const std::function<std::string()>& precheck,
                          const std::function<void(const std::string&)>& log);
void mpi_finalize();

}  // namespace skyisle::app
