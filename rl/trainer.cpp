// rl/trainer.cpp — the training loop of trainer.h (loop, rounds, the resume
// guarantee), wiring the pieces that each hold one concept:
//   rl/memory_plan.h     buffer_size = 0 resolved, and the memory refusal, before anything big
//   rl/learner.h         what a learning side gives the loop; red's is
//   rl/maddpg_learner.h  Rainbow-MADDPG (its warm start: rl/warm_start.h) or
//   rl/mappo_learner.h   MAPPO
//   rl/opponents.h       the blue side: scripted, curriculum, self-play, frozen, co-trained
//   rl/league_opponent.h the blue side of a league run (rl/league.h: PFSP, Elo)
//   rl/validation.h      validation battles and the best checkpoint
//   rl/training_rounds.h the run's scenario, pool, envs, learners and blue side, and a round over them
//   rl/rollout.h         one round of episodes over the VecEnv
//   rl/run_state.h       what a checkpoint holds, saved and loaded
//   rl/run_folder.h      config.json, metrics.csv, summary.json, checkpoints/ and latest
// A session: start (or resume), then rounds until the episodes are done, each
// followed by its metrics rows, a checkpoint when one is due, and the stop checks;
// then summary.json.
#include "rl/trainer.h"

#include <algorithm>
#include <chrono>

#include "rl/checkpoint.h"
#include "rl/league_opponent.h"
#include "rl/memory_plan.h"
#include "rl/opponents.h"
#include "rl/rollout.h"
#include "rl/training_rounds.h"
#include "rl/run_folder.h"
#include "rl/run_state.h"
#include "rl/validation.h"
#include "rl/worker_pool.h"
#include "sim/world/vec_env.h"

namespace skyisle::rl {

namespace {

using Clock = std::chrono::steady_clock;

// Where this session started, for the progress figures and the checkpoint cadence.
struct Session {
  Clock::time_point t0 = Clock::now();
  int start_episode = 0;
  int64_t start_steps = 0;
  int next_checkpoint = 0;
  int next_validation = 0;
  double wall() const { return std::chrono::duration<double>(Clock::now() - t0).count(); }
};

}  // namespace

struct Trainer::Impl {
  TrainConfig cfg;
  RunFolder folder;
  // The rounds' pieces (rl/training_rounds.h), under the names the loop uses.
  TrainingRounds rounds;
  sim::Scenario& scenario = rounds.scenario;
  std::unique_ptr<Learner>& red = rounds.red;
  BlueSide& blue = rounds.blue;
  std::vector<Learner*>& learners = rounds.learners;
  std::unique_ptr<Rollout>& rollout = rounds.rollout;
  std::unique_ptr<Validator> validator;  // validate_every > 0
  BestValidation best;
  RunCounters counters;
  bool bit_exact = true, resumed = false;
  std::string last_ckpt;
  RecentEpisodes recent;
  int stop_after = -1;
  const std::atomic<bool>* stop_flag = nullptr;

  Impl(const sim::Scenario& s, const TrainConfig& c, std::filesystem::path dir)
      : cfg(c), folder(std::move(dir)), rounds(s, cfg) {
    if (cfg.validate_every > 0) validator = std::make_unique<Validator>(scenario, cfg, *red);
    best.set_captures_first(cfg.validate_best == "captures");
  }

  // The checkpoint's parts besides the learners (rl/run_state.h), in this order.
  std::vector<const CheckpointPart*> saved_parts() const {
    std::vector<const CheckpointPart*> p;
    if (blue.league) p.push_back(&blue.league->league());
    if (validator) p.push_back(&best);
    return p;
  }
  std::vector<CheckpointPart*> loaded_parts() {
    std::vector<CheckpointPart*> p;
    if (blue.league) p.push_back(&blue.league->league());
    if (validator) p.push_back(&best);
    return p;
  }

  void save_checkpoint() {
    const std::vector<const Learner*> parts(learners.begin(), learners.end());
    const std::string previous = last_ckpt;
    last_ckpt = folder.write_checkpoint(save_run_state(cfg, scenario, counters, parts, saved_parts()),
                                        counters.episodes_done, cfg.keep_checkpoints);
    if (blue.league) folder.write_league(blue.league->league().csv());
    // auto: the replay buffer stays in the latest checkpoint only (docs/training.md
    // "Run-folder behaviour"); the one before is rewritten without it, once the
    // new one is complete and named by checkpoints/latest.
    if (cfg.checkpoint_buffer == CheckpointBuffer::Auto && !previous.empty() && previous != last_ckpt &&
        std::filesystem::exists(previous))
      drop_checkpoint_buffer(previous);
  }

  // The "checkpoints: ..." line printed when the run starts: the size of one,
  // how often one is written and the disk the kept ones take (docs/training.md
  // "Run-folder behaviour").
  std::string checkpoint_line() const {
    const std::vector<const Learner*> parts(learners.begin(), learners.end());
    const double mb = 1024.0 * 1024.0;
    const double state =
        double(save_run_state(cfg, scenario, counters, parts, saved_parts(), false).serialized_size()) / mb;
    double buffer = 0;
    for (const Learner* l : parts) buffer += double(l->full_buffer_bytes()) / mb;
    const int writes = (cfg.episodes + cfg.checkpoint_every - 1) / cfg.checkpoint_every;
    const int kept = std::max(1, std::min(cfg.keep_checkpoints, writes));
    char line[512];
    int n = std::snprintf(line, sizeof line, "checkpoints: every %d episodes and at the end (%d, the newest %d kept), ",
                          cfg.checkpoint_every, writes, kept);
    const size_t rest = sizeof line - size_t(n);
    const bool auto_fits = buffer <= double(cfg.checkpoint_buffer_max_mb);
    if (cfg.checkpoint_buffer == CheckpointBuffer::Never ||
        (cfg.checkpoint_buffer == CheckpointBuffer::Auto && !auto_fits))
      std::snprintf(line + n, rest, "%.1f MB each without the replay buffer (%.0f MB full): at most %.0f MB on disk",
                    state, buffer, kept * state);
    else if (cfg.checkpoint_buffer == CheckpointBuffer::Always)
      std::snprintf(line + n, rest, "up to %.0f MB each with the replay buffer: at most %.0f MB on disk",
                    state + buffer, kept * (state + buffer));
    else
      std::snprintf(line + n, rest,
                    "the latest up to %.0f MB with the replay buffer (for --resume), older ones %.1f MB: "
                    "at most %.0f MB on disk",
                    state + buffer, state, state + buffer + (kept - 1) * state);
    return line;
  }

  // resume = true: continue from checkpoints/latest, metrics.csv cut back to it.
  void resume_session(const MessageCallback& msg) {
    const std::string dir = folder.dir().string();
    if (!folder.has_run()) throw TrainError(dir + ": nothing to resume (no checkpoints/latest)");
    if (cfg.blue == "self")
      throw TrainError(dir + ": blue = self cannot resume (the pool of snapshots is not in the checkpoint); "
                       "league=1 keeps its pool in the checkpoint and resumes");
    if (cfg.bc_reg_lr > 0)
      throw TrainError(dir + ": bc_reg_lr > 0 cannot resume (the demonstrations of the BC term are "
                       "not in the checkpoint))");
    folder.drop_partial_writes();
    last_ckpt = resolve_checkpoint_path(dir);  // its buffer goes once a newer checkpoint is written
    bit_exact = load_run_state(last_ckpt, cfg, counters, learners, loaded_parts());
    resumed = true;
    folder.cut_metrics(counters.episodes_done, recent, blue.league != nullptr);
    if (blue.league) folder.write_league(blue.league->league().csv());
    if (validator) folder.cut_validation(counters.episodes_done);
    // The resumed run's own settings (e.g. more episodes) replace the old ones.
    folder.write_config(cfg);
    if (msg)
      msg("resumed at episode " + std::to_string(counters.episodes_done) +
          (bit_exact ? "" : " (replay buffer not in the checkpoint: the continuation is not bit-identical)"));
  }

  // resume = false: a fresh run folder, then the warm start.
  void start_session(const MessageCallback& msg) {
    if (folder.has_run())
      throw TrainError(folder.dir().string() +
                       ": already holds a run (checkpoints/latest); use --resume or another --out");
    // The warm start first: it may refuse its input (init_from), and a refused
    // run leaves no files behind.
    WarmStartSetup ws;
    ws.scenario = &scenario;
    ws.demo_blue = blue.opponent ? blue.opponent->demo_blue() : "rule";
    red->warm_start(ws, msg);
    folder.create();
    folder.write_config(cfg);
    folder.start_metrics(blue.league != nullptr);
    if (validator) folder.start_validation();
    if (cfg.bc_checkpoint == 1 && cfg.uses_bc()) save_checkpoint();  // episode 0: BC only
  }

  // The round's metrics.csv rows and progress callbacks.
  void report_round(int R, const Session& s, MetricsAppender& csv, const EpisodeCallback& on_episode) {
    const double wall = s.wall();
    const LearnerLosses losses = red->round_losses();
    for (int k = 0; k < R; ++k) {
      const sim::EpisodeMetrics& em = rollout->metrics(k);
      EpisodeRow row;
      if (blue.opponent) blue.opponent->record_outcome(k, em.outcome);  // in episode order
      if (blue.league) {
        row.league = true;
        row.elo_learner = blue.league->league().learner_rating();
        row.elo_rule = blue.league->league().anchor_rating();
      }
      row.episode = counters.episodes_done + k + 1;
      row.env_steps = counters.env_steps;
      row.avg_reward = em.average_reward;
      row.preservation = em.preservation;
      row.win = em.outcome == sim::Outcome::Win;
      row.captured = em.captured;
      row.kills = em.kills;
      row.losses = em.losses;
      row.actor_loss = losses.actor_loss;
      row.critic_loss = losses.critic_loss;
      row.mean_q = losses.mean_q;
      row.beta = losses.beta;
      row.updated = losses.updates > 0;
      row.wall_s = wall;
      csv.append(row);
      recent.add(row);
      if (!on_episode) continue;
      TrainProgress p;
      p.episode = row.episode;
      p.episodes = cfg.episodes;
      p.env_steps = counters.env_steps;
      p.steps_per_s = wall > 0 ? double(counters.env_steps - s.start_steps) / wall : 0;
      const int done_here = row.episode - s.start_episode;
      p.eta_s = done_here > 0 ? wall / done_here * (cfg.episodes - row.episode) : 0;
      p.recent_reward = recent.mean_reward();
      p.recent_preservation = recent.mean_preservation();
      p.updates = red->updates();
      on_episode(row, p);
    }
    csv.flush();
  }

  // Every validate_every episodes (at the first round end at or past each
  // multiple; rl/validation.h): a row of validation.csv, and best.safetensors
  // when it is the best validation so far. Before the checkpoint of the same
  // round, which so holds the best as it is after it.
  void validate_when_due(Session& s) {
    if (!validator || counters.episodes_done < s.next_validation) return;
    const ValidationResult r = validator->run(counters.episodes_done);
    folder.append_validation(validation_csv_row(r));
    if (best.offer(r)) {
      const std::vector<const Learner*> parts(learners.begin(), learners.end());
      folder.write_best(save_run_state(cfg, scenario, counters, parts, saved_parts(), false));
    }
    s.next_validation = (counters.episodes_done / cfg.validate_every + 1) * cfg.validate_every;
  }

  // Every checkpoint_every episodes and at the end; returns whether it saved.
  bool checkpoint_when_due(Session& s, MetricsAppender& csv) {
    if (counters.episodes_done < s.next_checkpoint && counters.episodes_done < cfg.episodes) return false;
    csv.sync();
    save_checkpoint();
    s.next_checkpoint = (counters.episodes_done / cfg.checkpoint_every + 1) * cfg.checkpoint_every;
    return true;
  }

  // stop_after, or the stop flag (SIGINT/SIGTERM): the round is complete, so it is
  // checkpointed. Returns whether to stop; sets interrupted for the flag.
  bool stop_requested(bool saved_now, MetricsAppender& csv, const MessageCallback& msg, bool& interrupted) {
    if (stop_after >= 0 && counters.episodes_done >= stop_after) return true;
    if (!stop_flag || !stop_flag->load()) return false;
    if (!saved_now) {
      csv.sync();
      save_checkpoint();
    }
    interrupted = true;
    if (msg)
      msg("interrupted: stopped after episode " + std::to_string(counters.episodes_done) + ", checkpoint " + last_ckpt);
    return true;
  }

  // The session's summary, its messages and summary.json.
  TrainSummary finish(const Session& s, bool interrupted, const MessageCallback& msg) {
    TrainSummary sum;
    sum.episodes = counters.episodes_done;
    sum.env_steps = counters.env_steps;
    sum.updates = red->updates();
    sum.wall_s = s.wall();
    sum.recent_reward = recent.mean_reward();
    sum.recent_preservation = recent.mean_preservation();
    sum.win_rate = recent.win_rate();
    sum.resumed = resumed;
    sum.bit_exact_resume = bit_exact;
    sum.last_checkpoint = last_ckpt;
    sum.interrupted = interrupted;
    if (msg)
      for (const std::string& note : red->end_of_run_notes()) msg(note);
    std::string warning;
    if (sum.updates == 0 && cfg.episodes > 0) {
      warning = "0 updates: warm-up never reached (" + std::to_string(red->transitions_stored()) +
                " transitions stored, warmup_steps=" + std::to_string(cfg.warmup_steps) +
                ", batch_size=" + std::to_string(cfg.batch_size) +
                "); the networks did not learn. Lower warmup_steps or run more/longer episodes";
      if (msg) msg("warning: " + warning);
    }
    folder.write_summary(summary_json(sum, cfg, scenario.name, warning));
    return sum;
  }
};

Trainer::Trainer(const sim::Scenario& scenario, const TrainConfig& cfg, std::filesystem::path run_dir)
    : impl_(std::make_unique<Impl>(scenario, cfg, std::move(run_dir))) {}
Trainer::~Trainer() = default;
void Trainer::stop_after(int episodes) { impl_->stop_after = episodes; }
void Trainer::stop_when(const std::atomic<bool>* flag) { impl_->stop_flag = flag; }

TrainSummary Trainer::run(bool resume, const EpisodeCallback& on_episode, const MessageCallback& on_message) {
  Impl& t = *impl_;
  if (on_message && !t.rounds.memory_line.empty()) on_message(t.rounds.memory_line);
  if (on_message) on_message(t.checkpoint_line());
  if (resume)
    t.resume_session(on_message);
  else
    t.start_session(on_message);
  Session s;
  s.start_episode = t.counters.episodes_done;
  s.start_steps = t.counters.env_steps;
  s.next_checkpoint = (t.counters.episodes_done / t.cfg.checkpoint_every + 1) * t.cfg.checkpoint_every;
  if (t.cfg.validate_every > 0)
    s.next_validation = (t.counters.episodes_done / t.cfg.validate_every + 1) * t.cfg.validate_every;
  bool interrupted = false;
  {
    MetricsAppender csv(t.folder);
    while (t.counters.episodes_done < t.cfg.episodes) {
      const int R = std::min(t.cfg.envs, t.cfg.episodes - t.counters.episodes_done);
      t.rounds.play_round(R, t.cfg.episodes, t.counters);
      t.report_round(R, s, csv, on_episode);
      t.counters.episodes_done += R;
      t.validate_when_due(s);
      const bool saved_now = t.checkpoint_when_due(s, csv);
      if (t.stop_requested(saved_now, csv, on_message, interrupted)) break;
    }
  }
  return t.finish(s, interrupted, on_message);
}

}  // namespace skyisle::rl
