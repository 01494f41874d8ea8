// app/experiment_runner.h — runs an experiment plan's jobs: each job trains with
// `skyisle train` and evaluates the final checkpoint with `skyisle eval` against
// every opponent of the plan's setting (100 missions each in the paper budget),
// as child processes of this very executable, J at a time. Separate processes keep
// one crashed or killed run from taking the others down and use both cores without
// sharing any state. A child dies with the runner (PR_SET_PDEATHSIG), so a killed
// runner leaves no orphan writing into its folders.
// A job is finished when OUT/runs/ID/eval_BLUE.json exists for every opponent
// (each written atomically by `eval`); --resume skips finished jobs and resumes
// unfinished training runs from their latest checkpoint.
// Under mpirun the jobs are spread over the ranks (app/experiment_mpi.h).
#pragma once
#include <functional>
#include <string>
#include <vector>

#include "app/experiment_plan.h"

namespace skyisle::app {

struct ExperimentOptions {
  std::string out_dir;
  std::string budget = "smoke";
  std::string setting;        // "" = the plan's default_setting
  int jobs = 2;
  bool resume = false;
  std::string repo_root;      // scenario paths in plans are relative to this
  std::string executable;     // the skyisle binary to spawn (default /proc/self/exe)
};

struct JobOutcome {
  ExperimentJob job;
  bool skipped = false;       // already finished (resume)
  bool ran = false;           // this process ran it (false: another rank's)
  int exit_code = 0;
  double wall_s = 0;
  std::string log;            // OUT/runs/ID/job.log
};

std::string job_dir(const ExperimentOptions& o, const ExperimentJob& j);
// All evaluation files of the job exist.
bool job_finished(const ExperimentPlan& plan, const ExperimentOptions& o, const ExperimentJob& job);
// The scenario file the job trains and evaluates on: the plan's, or (when the
// setting overrides the reward profile) OUT/runs/ID/scenario.json.
std::string job_scenario(const ExperimentPlan& plan, const ExperimentOptions& o, const ExperimentJob& job);

// The argument vectors of one job (without the executable), exposed for tests:
// train, then one eval per opponent of the setting.
std::vector<std::vector<std::string>> job_commands(const ExperimentPlan& plan, const ExperimentJob& job,
                                                   const ExperimentOptions& opts, bool resume_train);

// Runs the jobs whose indexes (into expand_jobs(plan)) are listed, opts.jobs at a
// time; returns one outcome per job of the plan (ran = false for the others).
std::vector<JobOutcome> run_jobs(const ExperimentPlan& plan, const ExperimentOptions& opts,
                                 const std::vector<size_t>& which,
                                 const std::function<void(const std::string&)>& log);
// Every job of the plan.
std::vector<JobOutcome> run_experiment(const ExperimentPlan& plan, const ExperimentOptions& opts,
                                       const std::function<void(const std::string&)>& log);

}  // namespace skyisle::app
