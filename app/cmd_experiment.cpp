// app/cmd_experiment.cpp — `skyisle experiment PLAN.json [--budget B] [--jobs J]
// [--out DIR] [--resume] [--report-only]`: reproduce the paper's experiments
// (issue 6) and write OUT/REPORT.md with tables and plots.
#include <CLI/CLI.hpp>

#include <cstdio>
#include <filesystem>
#include <memory>

#include "app/commands.h"
#include "app/experiment_plan.h"
#include "app/experiment_report.h"
#include "app/experiment_runner.h"

namespace skyisle::app {
namespace fs = std::filesystem;

namespace {

struct ExperimentArgs {
  std::string plan, out, budget = "smoke";
  int jobs = 2;
  bool resume = false, report_only = false;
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

void run(const ExperimentArgs& a, CommandResult& result) {
  ExperimentPlan plan;
  try {
    plan = load_experiment_plan(a.plan);
  } catch (const std::exception& e) {
    throw CliError(e.what());
  }
  if (!plan.budgets.count(a.budget)) {
    std::string names;
    for (const auto& [k, v] : plan.budgets) names += (names.empty() ? "" : ", ") + k;
    throw CliError("--budget: plan " + a.plan + " has no budget '" + a.budget + "' (it has: " + names + ")");
  }
  if (a.jobs < 1) throw CliError("--jobs: must be >= 1, got " + std::to_string(a.jobs));
  const std::string out = a.out.empty() ? "out/experiments/" + plan.name + "_" + a.budget : a.out;
  ExperimentOptions o;
  o.out_dir = out;
  o.budget = a.budget;
  o.jobs = a.jobs;
  o.resume = a.resume;
  o.repo_root = repo_root_for(a.plan);
  for (const auto& r : plan.runs)
    if (!fs::exists(fs::path(o.repo_root) / r.scenario))
      throw CliError(a.plan + ": runs: scenario " + r.scenario + " not found under " + o.repo_root);

  std::string command = "skyisle experiment " + a.plan + " --budget " + a.budget + " --jobs " +
                        std::to_string(a.jobs) + " --out " + out;
  int failed = 0;
  if (!a.report_only) {
    if (!a.resume && fs::exists(fs::path(out) / "runs") && !fs::is_empty(fs::path(out) / "runs"))
      throw CliError("--out: " + out + " already holds runs; pass --resume to continue them, or choose another --out");
    const auto jobs = expand_jobs(plan);
    std::printf("experiment %s: %zu runs (budget %s, %d at a time) -> %s\n", plan.name.c_str(), jobs.size(),
                a.budget.c_str(), a.jobs, out.c_str());
    std::fflush(stdout);
    auto outcomes = run_experiment(plan, o, [](const std::string& s) {
      std::printf("%s\n", s.c_str());
      std::fflush(stdout);
    });
    for (const auto& oc : outcomes) failed += (!oc.skipped && oc.exit_code != 0) ? 1 : 0;
  } else if (!fs::exists(out)) {
    throw CliError("--out: " + out + " does not exist (nothing to report)");
  }
  const auto plots = write_report(plan, out, a.budget, command);
  std::printf("report: %s/REPORT.md (%zu plots)\n", out.c_str(), plots.size());
  if (failed) {
    std::fprintf(stderr, "skyisle: experiment %s: %d run(s) failed; their logs are named above\n", plan.name.c_str(), failed);
    result.exit_code = 1;
  }
}

}  // namespace

void add_experiment_command(CLI::App& app, CommandResult& result) {
  auto a = std::make_shared<ExperimentArgs>();
  CLI::App* cmd = app.add_subcommand("experiment", "run an experiment plan (train + evaluate every run) and write REPORT.md");
  cmd->add_option("plan", a->plan, "plan JSON (experiments/table5.json, ablation.json, shapes.json)")->required();
  cmd->add_option("--budget", a->budget, "smoke | short | paper (episodes and steps per run)")->capture_default_str();
  cmd->add_option("--jobs", a->jobs, "runs trained at the same time")->capture_default_str();
  cmd->add_option("--out", a->out, "output folder (default out/experiments/NAME_BUDGET)");
  cmd->add_flag("--resume", a->resume, "skip finished runs, resume unfinished ones");
  cmd->add_flag("--report-only", a->report_only, "only (re)write REPORT.md and the plots");
  cmd->callback([a, &result] { run(*a, result); });
}

}  // namespace skyisle::app
