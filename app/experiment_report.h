// app/experiment_report.h — REPORT.md and PNG plots for a finished (or partly
// finished) experiment: per (group, variant) the mean and 95 % CI across seeds of
// the evaluation metrics, the paper's figure beside ours, improvement factors as
// in the paper's Table 5, a convergence-speed measure, and reward curves with a
// shaded band across seeds, drawn by skyisle's own renderer.
#pragma once
#include <cmath>
#include <string>
#include <vector>

#include "app/experiment_plan.h"
#include "app/statistics.h"

namespace skyisle::app {

// One run's evaluation against one opponent (OUT/runs/ID/eval_BLUE.json).
struct EvalFigures {
  bool ok = false;
  double reward = NAN, preservation = NAN, win = NAN, capture = NAN;
  int missions = 0, wins = 0, captures = 0;
};

struct RunResult {
  ExperimentJob job;
  bool trained = false, evaluated = false;   // evaluated: against every opponent
  std::vector<double> episode_reward, episode_preservation;  // training curve (metrics.csv)
  std::vector<EvalFigures> evals;            // per opponent of the setting, in its order
  double eval_reward = 0, eval_preservation = 0, eval_win = 0, eval_capture = 0;  // = evals[0]
  int eval_missions = 0;
  double train_wall_s = 0;
};

// A group's figures against one opponent: reward and preservation as mean and
// Student-t 95 % CI across seeds; win and capture rates as Wilson 95 % intervals
// over all missions of all seeds (within [0, 1] by construction).
struct GroupEval {
  MeanCi reward, preservation, win, capture;
};

struct GroupResult {
  std::string group, variant, key;
  std::vector<const RunResult*> runs;   // evaluated runs
  MeanCi reward, preservation, win, capture, episodes_to_90;   // against the first opponent
  std::vector<GroupEval> by_blue;       // per opponent
  double paper = NAN;
};

// Episodes until the smoothed training reward first reaches 90 % of the way from
// its first value to its final value (final = mean of the last 20 % of episodes;
// smoothing = moving average over 5 episodes). NaN when the curve is too short.
double episodes_to_90(const std::vector<double>& curve);

std::vector<RunResult> collect_results(const ExperimentPlan& plan, const ExperimentSetting& setting,
                                       const std::string& out_dir);
std::vector<GroupResult> aggregate(const ExperimentPlan& plan, const ExperimentSetting& setting,
                                   const std::vector<RunResult>& runs);

// Writes OUT/REPORT.md and OUT/*.png; returns the paths of the plots written.
// Nothing in them depends on how the runs were spread (--jobs, MPI ranks) except
// the training wall times.
std::vector<std::string> write_report(const ExperimentPlan& plan, const ExperimentSetting& setting,
                                      const std::string& out_dir, const std::string& budget,
                                      const std::string& command);

}  // namespace skyisle::app
