// app/experiment_runner.h — runs an experiment plan's jobs: each job trains with
// `skyisle train` and evaluates the final checkpoint with `skyisle eval` (100
// missions per checkpoint in the paper budget), as child processes of this very
// executable, J at a time. Separate processes keep one crashed or killed run from
// taking the others down and use both cores without sharing any state.
// A job is finished when OUT/runs/ID/eval.json exists (written atomically by
// `eval`); --resume skips finished jobs and resumes unfinished training runs.
#pragma once
#include <functional>
#include <string>
#include <vector>

#include "app/experiment_plan.h"

namespace skyisle::app {

struct ExperimentOptions {
  std::string out_dir;
  std::string budget = "smoke";
  int jobs = 2;
  bool resume = false;
  std::string repo_root;      // scenario paths in plans are relative to this
  std::string executable;     // the skyisle binary to spawn (default /proc/self/exe)
};

struct JobOutcome {
  ExperimentJob job;
  bool skipped = false;       // already finished (resume)
  int exit_code = 0;
  double wall_s = 0;
  std::string log;            // OUT/runs/ID/job.log
};

// The argument vectors of one job (without the executable), exposed for tests.
std::vector<std::vector<std::string>> job_commands(const ExperimentPlan& plan, const ExperimentJob& job,
                                                   const ExperimentOptions& opts, bool resume_train);

std::vector<JobOutcome> run_experiment(const ExperimentPlan& plan, const ExperimentOptions& opts,
                                       const std::function<void(const std::string&)>& log);

}  // namespace skyisle::app
