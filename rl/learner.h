// rl/learner.h — what a learning algorithm gives the trainer (rl/trainer.cpp).
//
// The trainer runs episodes in rounds (rl/trainer.h) and asks each learning side
// (red, and blue when it trains too) through this interface only:
//   rollouts    begin_round, begin_episode, observe, act, before_step,
//               add_transition, end_episode (rl/rollout.cpp calls them in that
//               order, per env where they take one);
//   updates     update() every update_every() env steps (off-policy: a replay
//               learner samples its buffer, paper Algorithm 1), end_round() after
//               every round (on-policy: the round's rollout storage is complete,
//               so advantages (GAE) and the epochs run there);
//   metrics     round_losses() for the loss columns of metrics.csv;
//   checkpoint  save/load of every tensor it needs to continue bit for bit
//               (networks, optimisers, its RNGs, its buffer when with_buffer),
//               save_spec/check_spec for the team it was built for;
//   warm start  optional (behaviour cloning, rl/warm_start.h), before round 1.
//
// A new algorithm plugs in as one file: a class deriving from Learner, built in
// make_red_learner() of rl/trainer.cpp for its config `variant`. An off-policy learner
// keeps a replay and returns train_every from update_every(); an on-policy one
// (e.g. MAPPO over entity networks) stores the round's transitions with the
// values and log-probabilities of its act(), returns 0 from update_every() and
// trains in end_round(). The rollout never looks inside: it hands a learner
// the arena of each env and the world-frame commands array to write its team's
// commands into (rl/network_side.h does the frames and rows for network sides).
#pragma once
#include <cstddef>
#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <vector>

#include "rl/env_adapter.h"
#include "rl/maddpg.h"
#include "rl/network_side.h"
#include "rl/safetensors.h"
#include "sim/world/action.h"
#include "sim/world/arena.h"
#include "sim/scenario/scenario.h"

namespace skyisle::rl {

using MessageCallback = std::function<void(const std::string&)>;

// Means over one round's updates (all 0 and updates = 0 when none ran: warm-up).
struct LearnerLosses {
  double actor_loss = 0, critic_loss = 0, mean_q = 0;
  int64_t updates = 0;
  double beta = 1;  // the round's PER importance exponent (1 without prioritized replay)
};

// What a warm start may use besides the learner's own config.
struct WarmStartSetup {
  const sim::Scenario* scenario = nullptr;  // the run's scenario (max_steps and rewards resolved)
  std::string demo_blue;                    // the scripted policy the demonstrations face
};

class Learner {
 public:
  virtual ~Learner() = default;
  virtual int team() const = 0;
  virtual const TeamSpec& spec() const = 0;

  // ---- rollouts ----
  // progress: episodes done / episodes of the run, constant over the round
  // (exploration and PER beta schedules).
  virtual void begin_round(double progress) = 0;
  virtual void begin_episode(int env, const sim::Arena& arena, uint64_t episode_seed) = 0;
  // This team's observations of env k (final: after its last step); parallel over envs.
  virtual void observe(int env, const sim::Arena& arena, bool final) = 0;
  // Commands of this team for the active envs, into actions [E][num_uavs].
  virtual void act(std::span<const int> active, const RolloutTasks& tasks, std::span<sim::UavAction> actions) = 0;
  // Env k is about to step with the commands act() chose; parallel over envs.
  virtual void before_step(int /*env*/, const sim::Arena& /*arena*/) {}
  // Env k stepped: its rewards and end flags are in arena.state().
  virtual void add_transition(int env, const sim::Arena& arena) = 0;
  // Env k's episode ended (after its add_transition).
  virtual void end_episode(int /*env*/, const sim::Arena& /*arena*/) {}

  // ---- updates ----
  // Env steps between update() calls; 0: none during the round.
  virtual int64_t update_every() const = 0;
  virtual void update() = 0;
  virtual void end_round() {}
  virtual LearnerLosses round_losses() const = 0;
  virtual int64_t updates() const = 0;             // gradient updates since the run began
  virtual int64_t transitions_stored() const = 0;  // for the "0 updates" warning

  // ---- checkpoint (rl/run_state.h walks the learners in this order) ----
  virtual void save_spec(SafetensorsWriter& w) const = 0;
  // Throws CheckpointError when the checkpoint's team differs from this one.
  virtual void check_spec(const SafetensorsFile& f, const std::string& path) const = 0;
  virtual size_t buffer_bytes() const = 0;  // what with_buffer adds to a checkpoint
  virtual size_t full_buffer_bytes() const = 0;  // the same once the buffer is full
  virtual void save(SafetensorsWriter& w, bool with_buffer) const = 0;
  virtual void load(const SafetensorsFile& f, bool with_buffer) = 0;

  // ---- warm start (optional) ----
  virtual void warm_start(const WarmStartSetup& /*setup*/, const MessageCallback& /*msg*/) {}
  // Lines for the end of the run (e.g. what self-imitation kept).
  virtual std::vector<std::string> end_of_run_notes() const { return {}; }
  // Actors that self-play (rl/opponents.h) can snapshot; null when the learner
  // has no MADDPG-layout actors (blue = self is then refused).
  virtual const Maddpg* actor_networks() const { return nullptr; }
};

}  // namespace skyisle::rl
