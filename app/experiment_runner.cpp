#include "app/experiment_runner.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "rl/trainer.h"
#include "sim/io/atomic_file.h"

extern char** environ;

namespace skyisle::app {
namespace fs = std::filesystem;

namespace {

// Runs `exe args...` with stdout/stderr appended to `log_path`; returns the exit
// code (128 + signal when killed). fork + execve rather than posix_spawn so the
// child can ask for SIGTERM when the thread that started it dies: a runner (or an
// MPI rank) that is killed takes its `train` child down instead of leaving it
// running into a folder that --resume is about to reuse. Between fork and execve
// only async-signal-safe calls are made.
int spawn_and_wait(const std::string& exe, const std::vector<std::string>& args, const std::string& log_path) {
  std::vector<char*> argv;
  argv.push_back(const_cast<char*>(exe.c_str()));
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  const pid_t parent = getpid();
  const pid_t pid = fork();
  if (pid < 0) return 127;
  if (pid == 0) {
    prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (getppid() != parent) _exit(127);  // the parent died before prctl
    const int out = open(log_path.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
    const int in = open("/dev/null", O_RDONLY);
    if (out < 0 || in < 0) _exit(127);
    dup2(in, 0);
    dup2(out, 1);
    dup2(out, 2);
    execve(exe.c_str(), argv.data(), environ);
    _exit(127);
  }
  int status = 0;
  while (waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) return 127;
  }
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  return 128 + (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
}

const ExperimentBudget& budget_of(const ExperimentPlan& plan, const ExperimentOptions& o) {
  const auto bit = plan.budgets.find(o.budget);
  if (bit == plan.budgets.end()) throw std::runtime_error(plan.source + ": budgets." + o.budget + ": no such budget");
  return bit->second;
}

// OUT/runs/ID/scenario.json: the plan's scenario with the setting's reward profile.
void write_job_scenario(const ExperimentPlan& plan, const ExperimentOptions& o, const ExperimentJob& job) {
  const ExperimentSetting& st = plan_setting(plan, o.setting);
  if (st.reward_profile.empty()) return;
  const fs::path src = fs::path(o.repo_root) / job.spec.scenario;
  std::ifstream in(src, std::ios::binary);
  if (!in) throw std::runtime_error(src.string() + ": cannot open scenario");
  std::stringstream ss;
  ss << in.rdbuf();
  nlohmann::ordered_json j;
  try {
    j = nlohmann::ordered_json::parse(ss.str());
  } catch (const std::exception& e) {
    throw std::runtime_error(src.string() + ": malformed JSON: " + e.what());
  }
  if (!j.is_object() || (j.contains("rewards") && !j["rewards"].is_object()))
    throw std::runtime_error(src.string() + ": rewards: expected an object");
  j["rewards"]["profile"] = st.reward_profile;
  sim::write_file_atomic(job_scenario(plan, o, job), j.dump(2) + "\n");
}

// `train` writes summary.json when it stops, also when it is interrupted; the run
// is complete when the summary counts every episode of the budget.
bool train_complete(const std::string& summary, int episodes) {
  std::ifstream in(summary, std::ios::binary);
  if (!in) return false;
  std::stringstream ss;
  ss << in.rdbuf();
  try {
    const auto j = nlohmann::json::parse(ss.str());
    return j.contains("episodes") && j["episodes"].is_number_integer() && j["episodes"].get<long long>() >= episodes;
  } catch (const std::exception&) {
    return false;
  }
}

}  // namespace

std::string job_dir(const ExperimentOptions& o, const ExperimentJob& j) {
  return (fs::path(o.out_dir) / "runs" / j.id).string();
}

bool job_finished(const ExperimentPlan& plan, const ExperimentOptions& o, const ExperimentJob& job) {
  for (const auto& blue : plan_setting(plan, o.setting).eval_blue)
    if (!fs::exists(fs::path(job_dir(o, job)) / eval_file_name(blue))) return false;
  return true;
}

std::string job_scenario(const ExperimentPlan& plan, const ExperimentOptions& o, const ExperimentJob& job) {
  if (plan_setting(plan, o.setting).reward_profile.empty())
    return (fs::path(o.repo_root) / job.spec.scenario).string();
  return job_dir(o, job) + "/scenario.json";
}

std::vector<std::vector<std::string>> job_commands(const ExperimentPlan& plan, const ExperimentJob& job,
                                                   const ExperimentOptions& o, bool resume_train) {
  const ExperimentBudget& b = budget_of(plan, o);
  const ExperimentSetting& st = plan_setting(plan, o.setting);
  const std::string dir = job_dir(o, job);
  const std::string scenario = job_scenario(plan, o, job);
  // The plan's settings lie over the keys' defaults (the paper's Table 2), not
  // over train's default recipe (docs/training.md "The default recipe").
  std::vector<std::string> train = {"train", scenario, "--recipe", "paper-table2", "--variant", job.spec.variant,
                                    "--blue", st.blue,
                                    "--seed", std::to_string(job.seed),
                                    "--episodes", std::to_string(b.episodes),
                                    "--max-steps", std::to_string(b.max_steps),
                                    "--out", dir + "/train"};
  // Budget overrides first, then the run's own: a run may refine its budget.
  std::map<std::string, std::string> set = b.set;
  for (const auto& [k, v] : job.spec.set) set[k] = v;
  for (const auto& [k, v] : set) {
    train.push_back("--set");
    train.push_back(k + "=" + v);
  }
  if (resume_train) train.push_back("--resume");
  std::vector<std::vector<std::string>> cmds = {train};
  // Evaluation missions use seeds disjoint from training (offset 1,000,000), the
  // same missions against every opponent.
  for (const auto& blue : st.eval_blue)
    cmds.push_back({"eval", dir + "/train", "--scenario", scenario, "--blue", blue,
                    "--episodes", std::to_string(b.eval_episodes),
                    "--max-steps", std::to_string(b.eval_max_steps),
                    "--seed", std::to_string(1000000 + job.seed),
                    "--json", dir + "/" + eval_file_name(blue)});
  return cmds;
}

std::vector<JobOutcome> run_jobs(const ExperimentPlan& plan, const ExperimentOptions& o,
                                 const std::vector<size_t>& which,
                                 const std::function<void(const std::string&)>& log) {
  budget_of(plan, o);
  plan_setting(plan, o.setting);
  if (o.jobs < 1) throw std::runtime_error("--jobs: must be >= 1");
  const std::vector<ExperimentJob> jobs = expand_jobs(plan);
  fs::create_directories(fs::path(o.out_dir) / "runs");
  const std::string exe = o.executable.empty() ? fs::read_symlink("/proc/self/exe").string() : o.executable;

  std::vector<JobOutcome> outcomes(jobs.size());
  for (size_t i = 0; i < jobs.size(); ++i) outcomes[i].job = jobs[i];
  std::atomic<size_t> next{0};
  std::mutex log_mutex;
  // "[i/n] ID: what" — formatted with snprintf (chained std::string + trips
  // GCC 12's false -Wrestrict, bug 105329).
  auto say = [&](size_t i, const std::string& id, const std::string& what) {
    char head[64];
    std::snprintf(head, sizeof head, "[%zu/%zu] ", i + 1, jobs.size());
    std::string line = head;
    line.append(id).append(": ").append(what);
    std::lock_guard<std::mutex> lock(log_mutex);
    if (log) log(line);
  };
  auto worker = [&] {
    for (size_t k = next++; k < which.size(); k = next++) {
      const size_t i = which[k];
      if (i >= jobs.size()) continue;
      const ExperimentJob& job = jobs[i];
      JobOutcome& out = outcomes[i];
      out.ran = true;
      const std::string dir = job_dir(o, job);
      out.log = dir + "/job.log";
      if (job_finished(plan, o, job)) {
        out.skipped = true;
        say(i, job.id, "finished earlier, skipped");
        continue;
      }
      const auto t0 = std::chrono::steady_clock::now();
      try {
        fs::create_directories(dir);
        write_job_scenario(plan, o, job);
      } catch (const std::exception& e) {
        out.exit_code = 1;
        say(i, job.id, std::string("FAILED: ") + e.what());
        continue;
      }
      const bool has_ckpt = fs::exists(dir + "/train/checkpoints/latest");
      say(i, job.id, has_ckpt ? "resuming" : "training");
      const auto cmds = job_commands(plan, job, o, has_ckpt);
      for (size_t c = 0; c < cmds.size(); ++c) {
        // Finished parts of an interrupted job are kept: a training run whose
        // summary counts the budget's episodes, evaluations already written.
        if (c == 0 && train_complete(dir + "/train/summary.json", budget_of(plan, o).episodes)) continue;
        if (c > 0 && fs::exists(cmds[c].back())) continue;
        out.exit_code = spawn_and_wait(exe, cmds[c], out.log);
        if (out.exit_code != 0) break;
      }
      out.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      char buf[96];
      if (out.exit_code == 0)
        std::snprintf(buf, sizeof buf, "done (%.1f s)", out.wall_s);
      else
        std::snprintf(buf, sizeof buf, "FAILED with exit code %d after %.1f s, see ", out.exit_code, out.wall_s);
      say(i, job.id, out.exit_code == 0 ? std::string(buf) : std::string(buf).append(out.log));
    }
  };
  std::vector<std::thread> pool;
  for (int k = 0; k < o.jobs; ++k) pool.emplace_back(worker);
  for (auto& t : pool) t.join();
  return outcomes;
}

std::vector<JobOutcome> run_experiment(const ExperimentPlan& plan, const ExperimentOptions& o,
                                       const std::function<void(const std::string&)>& log) {
  std::vector<size_t> all(expand_jobs(plan).size());
  for (size_t i = 0; i < all.size(); ++i) all[i] = i;
  return run_jobs(plan, o, all, log);
}

}  // namespace skyisle::app
