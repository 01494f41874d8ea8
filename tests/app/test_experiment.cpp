// tests/app/test_experiment.cpp — experiment plans, job expansion, the runner's
// command lines and the report's convergence measure (the end-to-end smoke run
// of all three shipped plans is the ctest `experiment_smoke_*`).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "app/experiment_plan.h"
#include "app/experiment_report.h"
#include "app/experiment_runner.h"

using namespace skyisle::app;
namespace fs = std::filesystem;

namespace {
std::string write_tmp(const std::string& name, const std::string& text) {
  fs::path p = fs::temp_directory_path() / ("skyisle_test_" + name);
  std::ofstream(p) << text;
  return p.string();
}
}  // namespace

TEST(ExperimentPlan, ShippedPlansLoadWithThreeSeedsAndAllBudgets) {
  for (const char* name : {"table5", "ablation", "shapes"}) {
    ExperimentPlan p = load_experiment_plan(std::string(SKYISLE_SOURCE_DIR) + "/experiments/" + name + ".json");
    EXPECT_GE(p.seeds.size(), 3u) << name;
    for (const char* b : {"smoke", "short", "paper"}) EXPECT_TRUE(p.budgets.count(b)) << name << " " << b;
    EXPECT_EQ(p.budgets["paper"].episodes, 100) << "paper Table 2";
    EXPECT_EQ(p.budgets["paper"].max_steps, 13000) << "paper Table 2";
    EXPECT_EQ(p.budgets["paper"].eval_episodes, 100) << "paper: 100 missions";
    for (const auto& r : p.runs)
      EXPECT_TRUE(fs::exists(std::string(SKYISLE_SOURCE_DIR) + "/" + r.scenario)) << r.scenario;
  }
  ExperimentPlan t5 = load_experiment_plan(std::string(SKYISLE_SOURCE_DIR) + "/experiments/table5.json");
  EXPECT_EQ(t5.runs.size(), 12u);  // six scales x {maddpg, rainbow}
  EXPECT_EQ(expand_jobs(t5).size(), 36u);
  EXPECT_DOUBLE_EQ(t5.paper_values.at("7v7/rainbow"), 14.0);  // paper Table 5
  EXPECT_DOUBLE_EQ(t5.paper_values.at("10v10/maddpg"), 7.3);
}

TEST(ExperimentPlan, ErrorsNameTheFieldAndTheFile) {
  auto expect_error = [](const std::string& text, const std::string& needle) {
    const std::string path = write_tmp("plan.json", text);
    try {
      load_experiment_plan(path);
      ADD_FAILURE() << "no error for " << text;
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  expect_error("{", "malformed JSON");
  expect_error(R"({"format":"x","version":1})", "format");
  expect_error(R"({"format":"skyisle.experiment","version":1,"seeds":[]})", "seeds");
  expect_error(R"({"format":"skyisle.experiment","version":1,"seeds":[1],"budgets":{"smoke":{"episodes":0,"max_steps":5}},"runs":[]})",
               "budgets.smoke.episodes");
  expect_error(R"({"format":"skyisle.experiment","version":1,"seeds":[1],"budgets":{"smoke":{"episodes":1,"max_steps":5}},"runs":[{"group":"a","scenario":3,"variant":"maddpg"}]})",
               "runs[0].scenario");
}

TEST(ExperimentRunner, CommandsCarryBudgetSeedAndOverrides) {
  ExperimentPlan p = load_experiment_plan(std::string(SKYISLE_SOURCE_DIR) + "/experiments/ablation.json");
  ExperimentOptions o;
  o.out_dir = "/tmp/x";
  o.budget = "smoke";
  o.repo_root = "/repo";
  auto jobs = expand_jobs(p);
  ASSERT_FALSE(jobs.empty());
  auto cmds = job_commands(p, jobs[0], o, false);
  ASSERT_EQ(cmds.size(), 2u);
  const auto& train = cmds[0];
  auto has = [](const std::vector<std::string>& v, const std::string& s) {
    return std::find(v.begin(), v.end(), s) != v.end();
  };
  EXPECT_EQ(train[0], "train");
  EXPECT_TRUE(has(train, "/repo/scenarios/7v7_rectangle.json"));
  EXPECT_TRUE(has(train, std::to_string(p.budgets["smoke"].episodes)));
  EXPECT_TRUE(has(train, "buffer_size=20000"));
  EXPECT_FALSE(has(train, "--resume"));
  EXPECT_TRUE(has(job_commands(p, jobs[0], o, true)[0], "--resume"));
  EXPECT_EQ(cmds[1][0], "eval");
  EXPECT_TRUE(has(cmds[1], "/tmp/x/runs/" + jobs[0].id + "/eval.json"));
  // Evaluation seeds never collide with training seeds.
  EXPECT_TRUE(has(cmds[1], std::to_string(1000000 + jobs[0].seed)));
}

TEST(ExperimentReport, EpisodesTo90OnKnownCurves) {
  // A step from 0 to 10 at episode 11: the 5-episode average first reaches 9
  // (90 % of the way) at episode 15.
  std::vector<double> step(30, 0.0);
  for (size_t i = 10; i < step.size(); ++i) step[i] = 10.0;
  EXPECT_DOUBLE_EQ(episodes_to_90(step), 15.0);
  // Linear ramp 0..99 over 100 episodes, final = mean of the last 20 = 89.5.
  std::vector<double> ramp(100);
  for (size_t i = 0; i < ramp.size(); ++i) ramp[i] = double(i);
  const double e = episodes_to_90(ramp);
  EXPECT_GT(e, 80);
  EXPECT_LT(e, 86);
  EXPECT_TRUE(std::isnan(episodes_to_90({1, 2})));
}
