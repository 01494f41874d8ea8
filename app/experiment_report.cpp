#include "app/experiment_report.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "render/chart.h"
#include "render/gl_renderer.h"
#include "render/png_writer.h"
#include "rl/trainer.h"
#include "sim/io/atomic_file.h"

namespace skyisle::app {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

std::string read_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// metrics.csv columns by header name.
std::map<std::string, std::vector<double>> read_csv_columns(const fs::path& p) {
  std::map<std::string, std::vector<double>> cols;
  std::ifstream in(p);
  std::string line;
  if (!std::getline(in, line)) return cols;
  std::vector<std::string> names;
  std::stringstream hs(line);
  for (std::string h; std::getline(hs, h, ',');) names.push_back(h);
  while (std::getline(in, line)) {
    std::stringstream ls(line);
    size_t k = 0;
    for (std::string cell; std::getline(ls, cell, ',') && k < names.size(); ++k) {
      char* end = nullptr;
      const double v = std::strtod(cell.c_str(), &end);
      cols[names[k]].push_back(end == cell.c_str() ? NAN : v);
    }
  }
  return cols;
}

double metric_mean(const json& j, const char* key) {
  if (!j.contains(key)) return NAN;
  const json& v = j.at(key);
  if (v.is_number()) return v.get<double>();
  if (v.is_object() && v.contains("mean") && v["mean"].is_number()) return v["mean"].get<double>();
  // `skyisle eval --json` writes [mean, ci_lo, ci_hi].
  if (v.is_array() && !v.empty() && v[0].is_number()) return v[0].get<double>();
  return NAN;
}

std::string fmt_ci(const MeanCi& m, int digits = 2) {
  if (m.n == 0) return "–";
  char buf[96];
  if (m.n < 2)
    std::snprintf(buf, sizeof buf, "%.*f (n=1)", digits, m.mean);
  else
    std::snprintf(buf, sizeof buf, "%.*f ± %.*f", digits, m.mean, digits, (m.hi - m.lo) / 2);
  return buf;
}

// A rate with its Wilson interval: "0.75 [0.41, 0.93]" (n = missions).
std::string fmt_rate(const MeanCi& m) {
  if (m.n == 0) return "–";
  char buf[96];
  std::snprintf(buf, sizeof buf, "%.2f [%.2f, %.2f]", m.mean, std::clamp(m.lo, 0.0, 1.0), std::clamp(m.hi, 0.0, 1.0));
  return buf;
}

// A fraction across seeds: "0.83 [0.27, 1.00]" (t interval clamped to [0, 1]).
std::string fmt_frac(const MeanCi& m) {
  if (m.n < 2) return fmt_ci(m);
  char buf[96];
  std::snprintf(buf, sizeof buf, "%.2f [%.2f, %.2f]", m.mean, m.lo, m.hi);
  return buf;
}

std::string blue_label(const std::string& blue) {
  if (blue == "maddpg") return "blue = its co-trained MADDPG side";
  if (blue == "rule") return "blue = the rule expert";
  return "blue = " + blue;
}

std::string fmt(double v, int digits = 2) {
  if (std::isnan(v)) return "–";
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

bool separated(const MeanCi& a, const MeanCi& b) { return a.n >= 2 && b.n >= 2 && (a.hi < b.lo || b.hi < a.lo); }

// Mean and 95 % CI per episode across seeds, truncated to the shortest curve.
render::ChartSeries curve_series(const std::string& label, const std::vector<const RunResult*>& runs,
                                 bool preservation, render::Rgba color) {
  render::ChartSeries s;
  s.label = label;
  s.color = color;
  size_t len = SIZE_MAX;
  for (const RunResult* r : runs)
    len = std::min(len, (preservation ? r->episode_preservation : r->episode_reward).size());
  if (runs.empty() || len == SIZE_MAX) return s;
  for (size_t e = 0; e < len; ++e) {
    std::vector<double> xs;
    for (const RunResult* r : runs) xs.push_back((preservation ? r->episode_preservation : r->episode_reward)[e]);
    const MeanCi m = mean_ci95(xs);
    s.x.push_back(double(e + 1));
    s.y.push_back(m.mean);
    s.lo.push_back(m.lo);
    s.hi.push_back(m.hi);
  }
  return s;
}

void draw_png(render::GlRenderer& gl, const render::DrawList& list, const fs::path& path) {
  render::Image img;
  gl.draw(list, img);
  render::write_png(path.string(), img);
}

}  // namespace

double episodes_to_90(const std::vector<double>& c) {
  const size_t n = c.size();
  if (n < 5) return NAN;
  std::vector<double> sm(n);
  for (size_t i = 0; i < n; ++i) {
    const size_t a = i >= 4 ? i - 4 : 0;
    double s = 0;
    for (size_t k = a; k <= i; ++k) s += c[k];
    sm[i] = s / double(i - a + 1);
  }
  const size_t tail = std::max<size_t>(1, n / 5);
  double fin = 0;
  for (size_t i = n - tail; i < n; ++i) fin += c[i];
  fin /= double(tail);
  const double start = sm[0];
  const double target = start + 0.9 * (fin - start);
  for (size_t i = 0; i < n; ++i)
    if ((fin >= start && sm[i] >= target) || (fin < start && sm[i] <= target)) return double(i + 1);
  return double(n);
}

std::vector<RunResult> collect_results(const ExperimentPlan& plan, const ExperimentSetting& setting,
                                       const std::string& out_dir) {
  std::vector<RunResult> out;
  for (const ExperimentJob& job : expand_jobs(plan)) {
    RunResult r;
    r.job = job;
    const fs::path dir = fs::path(out_dir) / "runs" / job.id;
    const fs::path csv = dir / "train" / "metrics.csv";
    if (fs::exists(csv)) {
      auto cols = read_csv_columns(csv);
      r.episode_reward = cols["avg_reward"];
      r.episode_preservation = cols["preservation"];
      if (!cols["wall_s"].empty()) r.train_wall_s = cols["wall_s"].back();
      r.trained = !r.episode_reward.empty();
    }
    r.evaluated = true;
    for (const std::string& blue : setting.eval_blue) {
      EvalFigures f;
      const fs::path ev = dir / eval_file_name(blue);
      if (fs::exists(ev)) {
        try {
          const json j = json::parse(read_text(ev));
          f.reward = metric_mean(j, "average_reward");
          f.preservation = metric_mean(j, "preservation");
          f.win = metric_mean(j, "win_rate");
          f.capture = metric_mean(j, "capture_rate");
          // `eval --json`: "missions" (count) with "episodes" as per-mission rows;
          // older files carry the count in "episodes".
          if (j.contains("missions") && j["missions"].is_number_integer())
            f.missions = j["missions"].get<int>();
          else if (j.contains("episodes") && j["episodes"].is_number_integer())
            f.missions = j["episodes"].get<int>();
          else if (j.contains("episodes") && j["episodes"].is_array())
            f.missions = static_cast<int>(j["episodes"].size());
          // Counts when `eval` wrote them, else from the rates.
          f.wins = j.contains("wins") && j["wins"].is_number_integer() ? j["wins"].get<int>()
                                                                       : int(std::lround(f.win * f.missions));
          f.captures = j.contains("captures") && j["captures"].is_number_integer()
                           ? j["captures"].get<int>()
                           : int(std::lround(f.capture * f.missions));
          f.ok = !std::isnan(f.reward) && f.missions > 0;
        } catch (const std::exception&) {
          f.ok = false;  // reported as missing below
        }
      }
      r.evaluated &= f.ok;
      r.evals.push_back(f);
    }
    if (!r.evals.empty() && r.evals[0].ok) {
      r.eval_reward = r.evals[0].reward;
      r.eval_preservation = r.evals[0].preservation;
      r.eval_win = r.evals[0].win;
      r.eval_capture = r.evals[0].capture;
      r.eval_missions = r.evals[0].missions;
    }
    out.push_back(std::move(r));
  }
  return out;
}

std::vector<GroupResult> aggregate(const ExperimentPlan& plan, const ExperimentSetting& setting,
                                   const std::vector<RunResult>& runs) {
  std::vector<GroupResult> groups;
  for (const auto& spec : plan.runs) {
    GroupResult g;
    g.group = spec.group;
    g.variant = spec.variant;
    g.key = job_key(spec);
    std::vector<double> cv;
    for (const RunResult& r : runs) {
      if (job_key(r.job.spec) != g.key || !r.evaluated) continue;
      g.runs.push_back(&r);
      const double e90 = episodes_to_90(r.episode_reward);
      if (!std::isnan(e90)) cv.push_back(e90);
    }
    for (size_t b = 0; b < setting.eval_blue.size(); ++b) {
      std::vector<double> rw, pr;
      int wins = 0, captures = 0, missions = 0;
      for (const RunResult* r : g.runs) {
        const EvalFigures& f = r->evals[b];
        rw.push_back(f.reward);
        pr.push_back(f.preservation);
        wins += f.wins;
        captures += f.captures;
        missions += f.missions;
      }
      GroupEval ge;
      ge.reward = mean_ci95(rw);
      ge.preservation = mean_ci95(pr);
      // Preservation is a fraction: its interval is clamped to [0, 1] like the rates'.
      ge.preservation.lo = std::clamp(ge.preservation.lo, 0.0, 1.0);
      ge.preservation.hi = std::clamp(ge.preservation.hi, 0.0, 1.0);
      ge.win = wilson_ci95(wins, missions);
      ge.capture = wilson_ci95(captures, missions);
      g.by_blue.push_back(ge);
    }
    if (!g.by_blue.empty()) {
      g.reward = g.by_blue[0].reward;
      g.preservation = g.by_blue[0].preservation;
      g.win = g.by_blue[0].win;
      g.capture = g.by_blue[0].capture;
    }
    g.episodes_to_90 = mean_ci95(cv);
    auto it = plan.paper_values.find(g.key);
    if (it != plan.paper_values.end()) g.paper = it->second;
    groups.push_back(std::move(g));
  }
  return groups;
}

namespace {

// REPORT.md's opening: what was run, by which command, at which budget.
void report_header(std::ostringstream& md, const ExperimentPlan& plan, const ExperimentSetting& setting,
                   const std::string& budget, const std::string& command, const std::vector<RunResult>& runs) {
  md << "# Experiment `" << plan.name << "` — setting `" << setting.name << "`, budget `" << budget << "`\n\n"
     << plan.description << "\n\n";
  md << "Setting `" << setting.name << "`: " << setting.description << " Blue while red trains: `" << setting.blue
     << "`; reward profile: `" << (setting.reward_profile.empty() ? "as in each scenario" : setting.reward_profile)
     << "`; evaluated against:";
  for (const auto& b : setting.eval_blue) md << " `" << b << "`";
  md << ".\n\n";
  md << "Produced by:\n\n```sh\n" << command << "\n```\n\n";
  const auto bud = plan.budgets.at(budget);
  int evaluated = 0;
  for (const auto& r : runs) evaluated += r.evaluated ? 1 : 0;
  md << "Budget: " << bud.episodes << " training episodes of at most " << bud.max_steps
     << " steps per run; evaluation over " << bud.eval_episodes << " missions of at most "
     << bud.eval_max_steps << " steps against each opponent; seeds";
  for (int s : plan.seeds) md << " " << s;
  md << ". Runs evaluated: " << evaluated << " of " << runs.size() << ".\n\n";
  md << "Average reward and preservation are means over seeds with 95 % Student-t confidence intervals "
        "(reward: ± half-width; preservation: [lo, hi] clamped to [0, 1]); each seed's figure is itself "
        "the mean over its evaluation missions. Win and "
        "capture rates pool the missions of all seeds: rate [95 % Wilson interval]. "
        "\"to 90 %\" = training episodes until the 5-episode moving average of the average reward "
        "first covers 90 % of the way from its start to its final level.\n\n";
}

// One table per evaluation opponent, a row per group.
void report_evaluations(std::ostringstream& md, const ExperimentPlan& plan, const ExperimentSetting& setting,
                        const std::vector<GroupResult>& groups) {
  const bool paper_is_pres = plan.paper_metric == "preservation";
  for (size_t b = 0; b < setting.eval_blue.size(); ++b) {
    md << "## Evaluation against " << blue_label(setting.eval_blue[b]) << (b == 0 ? " (headline)" : "") << "\n\n";
    md << "| group | variant | seeds | average reward | preservation | win rate | capture rate | paper ("
       << (paper_is_pres ? "preservation" : "average reward") << ") | episodes to 90 % |\n";
    md << "|---|---|---|---|---|---|---|---|---|\n";
    for (const auto& g : groups) {
      const GroupEval& e = g.by_blue[b];
      md << "| " << g.group << " | " << g.variant << " | " << e.reward.n << " | " << fmt_ci(e.reward) << " | "
         << fmt_frac(e.preservation) << " | " << fmt_rate(e.win) << " | " << fmt_rate(e.capture) << " | "
         << fmt(g.paper, paper_is_pres ? 2 : 1) << " | " << fmt_ci(g.episodes_to_90, 1) << " |\n";
    }
    md << "\n";
  }
  if (setting.eval_blue.size() > 1)
    md << "The comparisons below use the headline opponent (" << blue_label(setting.eval_blue[0]) << ").\n\n";

}

// Improvement factors (paper Table 5) wherever a group has both maddpg and rainbow.
// In the plan's order; only groups where both variants have evaluated runs.
void report_factors(std::ostringstream& md, const std::vector<GroupResult>& groups) {
  std::vector<std::pair<std::string, std::pair<const GroupResult*, const GroupResult*>>> pairs;
  for (const auto& g : groups) {
    auto it = std::find_if(pairs.begin(), pairs.end(), [&](const auto& p) { return p.first == g.group; });
    if (it == pairs.end()) it = pairs.insert(pairs.end(), {g.group, {nullptr, nullptr}});
    if (g.variant == "maddpg" && g.reward.n > 0) it->second.first = &g;
    if (g.variant == "rainbow" && g.reward.n > 0) it->second.second = &g;
  }
  bool any_pair = false;
  for (const auto& [name, p] : pairs) any_pair |= p.first && p.second;
  if (any_pair) {
    md << "## Rainbow-MADDPG vs MADDPG\n\n| group | MADDPG | Rainbow | factor (ours) | factor (paper) | "
          "CIs separate | convergence (episodes to 90 %, MADDPG → Rainbow) |\n|---|---|---|---|---|---|---|\n";
    for (const auto& [name, p] : pairs) {
      if (!p.first || !p.second) continue;
      const double ours = p.first->reward.mean != 0 ? p.second->reward.mean / p.first->reward.mean : NAN;
      const double paper = p.first->paper > 0 ? p.second->paper / p.first->paper : NAN;
      md << "| " << name << " | " << fmt_ci(p.first->reward) << " | " << fmt_ci(p.second->reward) << " | "
         << fmt(ours) << " | " << fmt(paper) << " | "
         << (separated(p.first->reward, p.second->reward)
                 ? (p.second->reward.mean > p.first->reward.mean ? "yes, Rainbow higher" : "yes, MADDPG higher")
                 : "no")
         << " | " << fmt(p.first->episodes_to_90.mean, 1) << " → " << fmt(p.second->episodes_to_90.mean, 1) << " |\n";
    }
    md << "\n";
  }
}

// The paper's ordering of preservation rates across the plan's groups.
void report_ordering(std::ostringstream& md, const std::vector<GroupResult>& groups) {
  {
    md << "## Ordering of preservation rates\n\n";
    bool ordered = true, all_sep = true;
    for (size_t i = 1; i < groups.size(); ++i) {
      const bool up = groups[i].preservation.mean > groups[i - 1].preservation.mean;
      const bool sep = separated(groups[i].preservation, groups[i - 1].preservation);
      ordered &= up;
      all_sep &= sep && up;
      md << "- " << groups[i - 1].variant << " (" << fmt_frac(groups[i - 1].preservation) << ") "
         << (up ? "<" : "≥") << " " << groups[i].variant << " (" << fmt_frac(groups[i].preservation) << "): "
         << (sep ? "intervals separate" : "intervals overlap") << "\n";
    }
    md << "\nThe paper's ordering " << (ordered ? "holds in the means" : "does NOT hold in the means")
       << (all_sep ? ", with separated confidence intervals" : ordered ? ", but not with separated confidence intervals" : "")
       << ".\n\n";
  }

}

// The reward curves and the bar chart as PNGs in out_dir; returns their file names.
std::vector<std::string> report_plots(const ExperimentPlan& plan, const std::vector<GroupResult>& groups,
                                      const std::vector<RunResult>& runs, const std::string& out_dir) {
  const bool paper_is_pres = plan.paper_metric == "preservation";
  std::vector<std::string> plots;
  render::GlRenderer gl(960, 540);
  render::DrawList list;
  std::map<std::string, std::vector<const GroupResult*>> by_group;
  for (const auto& g : groups) by_group[g.group].push_back(&g);
  const bool one_chart = groups.size() <= 4;
  auto curves_png = [&](const std::string& title, const std::vector<const GroupResult*>& gs,
                        const std::string& file) {
    render::LineChart chart;
    chart.title = title;
    chart.x_label = "training episode";
    chart.y_label = "average reward (red), mean and 95 % CI across seeds";
    int k = 0;
    for (const GroupResult* g : gs) {
      std::vector<const RunResult*> trained;
      for (const auto& r : runs)
        if (job_key(r.job.spec) == g->key && r.trained) trained.push_back(&r);
      auto s = curve_series(one_chart && gs.size() > 1 && by_group.size() > 1 ? g->group : g->group + " " + g->variant,
                            trained, false, render::chart_color(k++));
      if (!s.x.empty()) chart.series.push_back(std::move(s));
    }
    if (chart.series.empty()) return;
    render::build_line_chart(chart, gl.font(), 960, 540, list);
    draw_png(gl, list, fs::path(out_dir) / file);
    plots.push_back(file);
  };
  if (one_chart) {
    std::vector<const GroupResult*> all;
    for (const auto& g : groups) all.push_back(&g);
    curves_png(plan.name + ": training reward per episode", all, plan.name + "_reward_curves.png");
  } else {
    for (const auto& [name, gs] : by_group)
      curves_png(plan.name + " " + name + ": training reward per episode", gs, plan.name + "_" + name + "_reward_curves.png");
  }
  {
    render::BarChart bars;
    bars.title = plan.name + ": " + (paper_is_pres ? "combat power preservation" : "average reward") +
                 " over evaluation missions";
    bars.y_label = paper_is_pres ? "preservation rate (95 % CI across seeds)" : "average reward (95 % CI across seeds)";
    bars.reference_label = "paper";
    int k = 0;
    double lo_min = 0;
    for (const auto& g : groups) {
      const MeanCi& m = paper_is_pres ? g.preservation : g.reward;
      render::ChartBar b;
      b.label = by_group.size() > 1 && groups.size() > by_group.size() ? g.group + " " + (g.variant == "rainbow" ? "R" : "M") : g.group;
      b.value = m.n ? m.mean : 0;
      if (m.n >= 2) { b.lo = m.lo; b.hi = m.hi; lo_min = std::min(lo_min, m.lo); }
      lo_min = std::min(lo_min, b.value);
      b.reference = g.paper;
      b.color = render::chart_color(by_group.size() > 1 && groups.size() > by_group.size() ? (g.variant == "rainbow" ? 1 : 0) : k);
      ++k;
      bars.bars.push_back(b);
    }
    bars.y_min = lo_min < 0 ? lo_min * 1.1 : 0;
    render::build_bar_chart(bars, gl.font(), 960, 540, list);
    const std::string file = plan.name + (paper_is_pres ? "_preservation_bars.png" : "_reward_bars.png");
    draw_png(gl, list, fs::path(out_dir) / file);
    plots.push_back(file);
  }
  return plots;
}

// The plots, then a row per run with its training and evaluation figures.
void report_runs(std::ostringstream& md, const ExperimentSetting& setting, const std::vector<RunResult>& runs,
                 const std::vector<std::string>& plots) {
  md << "## Plots\n\n";
  for (const auto& p : plots) md << "![" << p << "](" << p << ")\n\n";
  md << "## Runs\n\n| run | trained episodes | training wall s |";
  for (const auto& b : setting.eval_blue) md << " missions v " << b << " | average reward v " << b << " | preservation v " << b << " |";
  md << "\n|---|---|---|";
  for (size_t b = 0; b < setting.eval_blue.size(); ++b) md << "---|---|---|";
  md << "\n";
  for (const auto& r : runs) {
    md << "| " << r.job.id << " | " << r.episode_reward.size() << " | " << fmt(r.train_wall_s, 1) << " |";
    for (const EvalFigures& f : r.evals)
      md << " " << f.missions << " | " << (f.ok ? fmt(f.reward) : "missing") << " | "
         << (f.ok ? fmt(f.preservation) : "missing") << " |";
    md << "\n";
  }
}

}  // namespace

std::vector<std::string> write_report(const ExperimentPlan& plan, const ExperimentSetting& setting,
                                      const std::string& out_dir, const std::string& budget,
                                      const std::string& command) {
  const std::vector<RunResult> runs = collect_results(plan, setting, out_dir);
  const std::vector<GroupResult> groups = aggregate(plan, setting, runs);
  std::ostringstream md;
  report_header(md, plan, setting, budget, command, runs);
  report_evaluations(md, plan, setting, groups);
  report_factors(md, groups);
  if (plan.paper_metric == "preservation" && groups.size() >= 2) report_ordering(md, groups);
  const std::vector<std::string> plots = report_plots(plan, groups, runs, out_dir);
  report_runs(md, setting, runs, plots);
  sim::write_file_atomic(fs::path(out_dir) / "REPORT.md", md.str());
  return plots;
}

}  // namespace skyisle::app
