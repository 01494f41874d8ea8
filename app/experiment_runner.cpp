#include "app/experiment_runner.h"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <mutex>
#include <stdexcept>
#include <thread>

extern char** environ;

namespace skyisle::app {
namespace fs = std::filesystem;

namespace {

std::string job_dir(const ExperimentOptions& o, const ExperimentJob& j) {
  return (fs::path(o.out_dir) / "runs" / j.id).string();
}

// Spawns `exe args...` with stdout/stderr appended to `log_path`; returns the exit code.
int spawn_and_wait(const std::string& exe, const std::vector<std::string>& args,
                   const std::string& log_path) {
  std::vector<char*> argv;
  argv.push_back(const_cast<char*>(exe.c_str()));
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 1, log_path.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
  posix_spawn_file_actions_adddup2(&fa, 1, 2);
  posix_spawn_file_actions_addopen(&fa, 0, "/dev/null", O_RDONLY, 0);
  pid_t pid = 0;
  const int rc = posix_spawn(&pid, exe.c_str(), &fa, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  if (rc != 0) return 127;
  int status = 0;
  while (waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) return 127;
  }
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  return 128 + (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
}

}  // namespace

std::vector<std::vector<std::string>> job_commands(const ExperimentPlan& plan, const ExperimentJob& job,
                                                   const ExperimentOptions& o, bool resume_train) {
  const auto bit = plan.budgets.find(o.budget);
  if (bit == plan.budgets.end()) throw std::runtime_error(plan.source + ": budgets." + o.budget + ": no such budget");
  const ExperimentBudget& b = bit->second;
  const std::string dir = job_dir(o, job);
  const std::string scenario = (fs::path(o.repo_root) / job.spec.scenario).string();
  std::vector<std::string> train = {"train", scenario, "--variant", job.spec.variant,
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
  // Evaluation missions use seeds disjoint from training (offset 1,000,000).
  std::vector<std::string> eval = {"eval", dir + "/train", "--scenario", scenario,
                                   "--episodes", std::to_string(b.eval_episodes),
                                   "--max-steps", std::to_string(b.eval_max_steps),
                                   "--seed", std::to_string(1000000 + job.seed),
                                   "--json", dir + "/eval.json"};
  return {train, eval};
}

std::vector<JobOutcome> run_experiment(const ExperimentPlan& plan, const ExperimentOptions& o,
                                       const std::function<void(const std::string&)>& log) {
  if (plan.budgets.find(o.budget) == plan.budgets.end())
    throw std::runtime_error("--budget: plan " + plan.source + " has no budget '" + o.budget + "'");
  if (o.jobs < 1) throw std::runtime_error("--jobs: must be >= 1");
  const std::vector<ExperimentJob> jobs = expand_jobs(plan);
  fs::create_directories(fs::path(o.out_dir) / "runs");
  const std::string exe = o.executable.empty() ? fs::read_symlink("/proc/self/exe").string() : o.executable;

  std::vector<JobOutcome> outcomes(jobs.size());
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
    for (size_t i = next++; i < jobs.size(); i = next++) {
      const ExperimentJob& job = jobs[i];
      JobOutcome& out = outcomes[i];
      out.job = job;
      const std::string dir = job_dir(o, job);
      out.log = dir + "/job.log";
      if (fs::exists(dir + "/eval.json")) {
        out.skipped = true;
        say(i, job.id, "finished earlier, skipped");
        continue;
      }
      fs::create_directories(dir);
      const bool has_ckpt = fs::exists(dir + "/train/checkpoints/latest");
      const auto t0 = std::chrono::steady_clock::now();
      say(i, job.id, has_ckpt ? "resuming" : "training");
      for (const auto& args : job_commands(plan, job, o, has_ckpt)) {
        out.exit_code = spawn_and_wait(exe, args, out.log);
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

}  // namespace skyisle::app
