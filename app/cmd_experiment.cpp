// app/cmd_experiment.cpp — `skyisle experiment PLAN.json [--setting S] [--budget B]
// [--jobs J] [--out DIR] [--resume] [--report-only]`: reproduce the paper's
// experiments (README "Experiments") and write OUT/REPORT.md with tables and
// plots. Under `mpirun -np N [--hostfile H]` the runs are spread over the ranks
// (docs/distributed.md).
#include <CLI/CLI.hpp>

#include <cstdio>
#include <filesystem>
#include <memory>

#include "app/commands.h"
#include "app/experiment_mpi.h"
#include "app/experiment_plan.h"
#include "app/experiment_report.h"
#include "app/experiment_runner.h"

namespace skyisle::app {
namespace fs = std::filesystem;

namespace {

struct ExperimentArgs {
  std::string plan, out, budget = "smoke", setting;
  int jobs = 2;
  bool jobs_given = false;
  bool resume = false, report_only = false;
  std::vector<std::string> groups;  // empty: every group of the plan
};

// Plans name scenarios relative to the repository; find it from the plan's folder.
std::string repo_root_for(const std::string& plan_path) {
  fs::path dir = fs::absolute(plan_path).parent_path();
  for (fs::path d = dir; !d.empty(); d = d.parent_path()) {
    if (fs::exists(d / "scenarios")) return d.string();
    if (d == d.root_path()) break;
  }
  return dir.string();
}

struct MpiFinalizer {
  ~MpiFinalizer() { mpi_finalize(); }
};

void run(const ExperimentArgs& a, CommandResult& result) {
  ExperimentPlan plan;
  try {
    plan = load_experiment_plan(a.plan);
    if (!a.groups.empty()) plan = select_groups(plan, a.groups);
  } catch (const std::exception& e) {
    throw CliError(e.what());
  }
  if (!plan.budgets.count(a.budget)) {
    std::string names;
    for (const auto& [k, v] : plan.budgets) names += (names.empty() ? "" : ", ") + k;
    throw CliError("--budget: plan " + a.plan + " has no budget '" + a.budget + "' (it has: " + names + ")");
  }
  const ExperimentSetting* setting = nullptr;
  try {
    setting = &plan_setting(plan, a.setting);
  } catch (const std::exception& e) {
    throw CliError(e.what());
  }
  const bool mpi = launched_by_mpirun() && !a.report_only;
  if (mpi && !built_with_mpi())
    throw CliError("started by mpirun, but this skyisle was built without MPI (SKYISLE_MPI=OFF; docs/distributed.md)");
  // Under MPI every rank is one process: one run at a time per rank unless asked.
  const int jobs = mpi && !a.jobs_given ? 1 : a.jobs;
  if (jobs < 1) throw CliError("--jobs: must be >= 1, got " + std::to_string(jobs));
  const std::string out = a.out.empty()
                              ? "out/experiments/" + plan.name + "_" + setting->name + "_" + a.budget
                              : a.out;
  ExperimentOptions o;
  o.out_dir = out;
  o.budget = a.budget;
  o.setting = setting->name;
  o.jobs = jobs;
  o.resume = a.resume;
  o.repo_root = repo_root_for(a.plan);
  for (size_t i = 0; i < plan.runs.size(); ++i)
    if (!fs::exists(fs::path(o.repo_root) / plan.runs[i].scenario))
      throw CliError(a.plan + ": runs[" + std::to_string(i) + "].scenario: " + plan.runs[i].scenario +
                     " not found under " + o.repo_root);

  // The command as a reader would retype it; how the runs were spread is left out
  // so that a report does not depend on it.
  std::string command = "skyisle experiment " + a.plan + " --setting " + setting->name + " --budget " + a.budget;
  if (!a.groups.empty()) {
    command += " --groups ";
    for (size_t i = 0; i < a.groups.size(); ++i) command += (i ? "," : "") + a.groups[i];
  }
  command += " --out " + out;
  const auto precheck = [&]() -> std::string {
    if (!a.resume && fs::exists(fs::path(out) / "runs") && !fs::is_empty(fs::path(out) / "runs"))
      return "--out: " + out + " already holds runs; pass --resume to continue them, or choose another --out";
    return "";
  };
  auto say = [](const std::string& s) {
    std::printf("%s\n", s.c_str());
    std::fflush(stdout);
  };
  int failed = 0;
  MpiFinalizer finalizer;
  if (a.report_only) {
    if (!fs::exists(out)) throw CliError("--out: " + out + " does not exist (nothing to report)");
  } else if (mpi) {
    MpiRun r = run_experiment_mpi(plan, o, precheck, say);
    if (!r.error.empty()) {
      if (r.rank == 0) throw CliError(r.error);
      result.exit_code = 1;
      return;
    }
    if (r.rank != 0) return;   // rank 0 writes the report
    failed = r.failed;
  } else {
    if (const std::string err = precheck(); !err.empty()) throw CliError(err);
    const auto jobs_list = expand_jobs(plan);
    std::printf("experiment %s (setting %s): %zu runs (budget %s, %d at a time) -> %s\n", plan.name.c_str(),
                setting->name.c_str(), jobs_list.size(), a.budget.c_str(), jobs, out.c_str());
    std::fflush(stdout);
    for (const auto& oc : run_experiment(plan, o, say)) failed += (!oc.skipped && oc.exit_code != 0) ? 1 : 0;
  }
  const auto plots = write_report(plan, *setting, out, a.budget, command);
  std::printf("report: %s/REPORT.md (%zu plots)\n", out.c_str(), plots.size());
  if (failed) {
    std::fprintf(stderr, "skyisle: experiment %s: %d run(s) failed; their logs are named above\n", plan.name.c_str(), failed);
    result.exit_code = 1;
  }
}

}  // namespace

void add_experiment_command(CLI::App& app, CommandResult& result) {
  auto a = std::make_shared<ExperimentArgs>();
  CLI::App* cmd = app.add_subcommand(
      "experiment",
      "run an experiment plan (train + evaluate every run) and write REPORT.md\n"
      "  e.g. skyisle experiment experiments/ablation.json --budget smoke --out out/abl\n"
      "       mpirun -np 4 --hostfile hosts skyisle experiment experiments/ablation.json --budget paper "
      "--out /shared/abl   (docs/distributed.md)");
  cmd->add_option("plan", a->plan, "plan JSON (experiments/table5.json, ablation.json, shapes.json)")->required();
  cmd->add_option("--setting", a->setting,
                  "paper (blue = co-trained MADDPG, Table 1 rewards) | rule-blue | mission (default: the plan's "
                  "default_setting)");
  cmd->add_option("--budget", a->budget, "smoke | short | paper (episodes and steps per run)")->capture_default_str();
  cmd->add_option("--jobs", a->jobs, "runs trained at the same time (per MPI rank; default 1 under mpirun)")
      ->capture_default_str()
      ->each([a](const std::string&) { a->jobs_given = true; });
  cmd->add_option("--out", a->out, "output folder (default out/experiments/NAME_SETTING_BUDGET)");
  cmd->add_flag("--resume", a->resume, "skip finished runs, resume unfinished ones from their last checkpoint");
  cmd->add_flag("--report-only", a->report_only, "only (re)write REPORT.md and the plots");
  cmd->add_option("--groups", a->groups,
                  "only the runs of these groups (rows of the report), e.g. --groups 10v10 or --groups 5v5,6v6; "
                  "the report covers them alone")
      ->delimiter(',');
  cmd->callback([a, &result] { run(*a, result); });
}

}  // namespace skyisle::app
