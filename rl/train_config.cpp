// rl/train_config.cpp — the one table of config keys (train_config.h) and
// everything that walks it: --set, JSON, range checks, suggestions, warnings
// about keys without effect, and docs/train-config-reference.md.
#include "rl/train_config.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <sstream>
#include <system_error>
#include <type_traits>
#include <variant>

#include "sim/io/close_names.h"
#include "sim/scenario/scenario_fields.h"

namespace skyisle::rl {
namespace {

using Member = std::variant<int TrainConfig::*, int64_t TrainConfig::*, uint64_t TrainConfig::*,
                            double TrainConfig::*, std::string TrainConfig::*, Variant TrainConfig::*,
                            PriorityMode TrainConfig::*, AllocationChoice TrainConfig::*,
                            SilFilter TrainConfig::*, CheckpointBuffer TrainConfig::*, Residual TrainConfig::*,
                            Architecture TrainConfig::*, Algorithm TrainConfig::*>;

template <typename T>
constexpr bool is_config_enum = std::is_enum_v<T>;

// The groups of docs/train-config-reference.md, in its order.
enum class Group : uint8_t {
  Run, Opponents, Networks, Entity, Replay, Nstep, Cadence, Exploration, WarmStart, FineTuning, SelfImitation,
  ResidualActors, Rewards, Checkpoints, Algorithm, Ppo, League, Validation
};
struct GroupInfo {
  Group group;
  const char* name;
  const char* doc;
};
constexpr GroupInfo kGroups[] = {
    {Group::Run, "run", "The run's shape: the ablation variant (paper section 4, Figure 6), episodes, seed, parallelism."},
    {Group::Opponents, "self-play and opponents", "What blue flies while red learns (docs/training.md \"Opponent curriculum\", \"Self-play\")."},
    {Group::Networks, "networks", "Network sizes and the optimiser (paper Table 2 and section 4.1; public MADDPG code)."},
    {Group::Entity, "entity", "Entity networks (docs/training.md \"Entity networks\")."},
    {Group::Replay, "replay", "The replay buffer and prioritized replay (paper Table 2 and section 2.2)."},
    {Group::Nstep, "n-step", "Multi-step returns (paper 4.1, Hessel et al.)."},
    {Group::Cadence, "cadence", "When updates run (docs/training.md \"Horizon and update cadence\")."},
    {Group::Exploration, "exploration", "Noise of the training rollouts."},
    {Group::WarmStart, "warm start (BC)", "Behaviour cloning before RL (paper 2.2 (3); docs/training.md \"Behaviour cloning and DAgger\")."},
    {Group::FineTuning, "fine-tuning", "RL near the clone (docs/training.md \"Fine-tuning near the clone\")."},
    {Group::SelfImitation, "self-imitation", "The learner's own won episodes in the BC term (docs/training.md; Oh et al. 2018)."},
    {Group::ResidualActors, "residual", "Residual actors on a scripted expert (docs/training.md \"Residual on the expert\")."},
    {Group::Rewards, "rewards", "Reward allocation of the learning side (paper 2.1.3)."},
    {Group::Checkpoints, "checkpoints", "What is saved and how often (docs/training.md \"Run-folder behaviour\")."},
    {Group::Algorithm, "algorithm", "Red's learning algorithm (rl/learner.h): the paper's Rainbow-MADDPG or MAPPO (Yu et al. 2022)."},
    {Group::Ppo, "ppo", "MAPPO's PPO settings (rl/mappo_learner.h, rl/ppo_loss.h; Yu et al. 2022)."},
    {Group::League, "league", "A league of opponents for red: the rule expert and snapshots of red, drawn by prioritized fictitious self-play, with Elo ratings (rl/league.h; docs/training.md \"League\"; Vinyals et al. 2019)."},
    {Group::Validation, "validation", "Greedy battles against the rule expert on fixed missions, validation.csv and the best checkpoint (docs/training.md \"Validation and the best checkpoint\")."},
};

// A key's documented range: [lo, hi], (lo, hi] when lo_open, no upper bound when
// hi is infinite. `zero` also admits 0 with that meaning; `note` explains a bound.
constexpr double kNoLimit = std::numeric_limits<double>::infinity();
struct KeyRange {
  bool none = true;
  double lo = 0, hi = kNoLimit;
  bool lo_open = false;
  const char* zero = nullptr;
  const char* note = nullptr;
};
constexpr KeyRange any() { return {}; }
constexpr KeyRange at_least(double lo, const char* note = nullptr) { return {false, lo, kNoLimit, false, nullptr, note}; }
constexpr KeyRange above(double lo) { return {false, lo, kNoLimit, true, nullptr, nullptr}; }
constexpr KeyRange within(double lo, double hi) { return {false, lo, hi, false, nullptr, nullptr}; }
constexpr KeyRange above_to(double lo, double hi) { return {false, lo, hi, true, nullptr, nullptr}; }
constexpr KeyRange zero_or_at_least(const char* zero, double lo) { return {false, lo, kNoLimit, false, zero, nullptr}; }

// When a key has an effect. `off` completes "KEY=VALUE has no effect: ..." and is
// asked only when `on` is false.
struct Condition {
  const char* when;
  bool (*on)(const TrainConfig&);
  std::string (*off)(const TrainConfig&);
};
std::string of_variant(const TrainConfig& c) { return std::string(" for variant ") + variant_name(c.variant); }

constexpr Condition kPer{"the variant uses prioritized replay (all but maddpg)",
                         [](const TrainConfig& c) { return c.uses_per(); },
                         [](const TrainConfig& c) { return "prioritized replay is off" + of_variant(c); }};
constexpr Condition kNstep{"the variant uses n-step returns (maddpg+per+nstep, rainbow)",
                           [](const TrainConfig& c) { return c.uses_nstep(); },
                           [](const TrainConfig& c) { return "n-step returns are off" + of_variant(c); }};
constexpr Condition kBcVariant{"variant = rainbow", [](const TrainConfig& c) { return c.uses_bc(); },
                               [](const TrainConfig& c) { return "the behaviour-cloning warm start is off" + of_variant(c); }};
bool warm_start_runs(const TrainConfig& c) { return c.uses_bc() && c.bc_episodes > 0; }
std::string warm_start_off(const TrainConfig& c) {
  return c.uses_bc() ? std::string("the behaviour-cloning warm start is off (bc_episodes=0)") : kBcVariant.off(c);
}
constexpr Condition kWarmStart{"variant = rainbow and bc_episodes > 0", warm_start_runs, warm_start_off};
constexpr Condition kFromCheckpoint{
    "the warm start runs from a checkpoint (bc_source not rule)",
    [](const TrainConfig& c) { return warm_start_runs(c) && c.bc_source != "rule"; },
    [](const TrainConfig& c) {
      return warm_start_runs(c) ? std::string("it filters checkpoint demonstrations, and bc_source=rule") : warm_start_off(c);
    }};
bool dagger_possible(const TrainConfig& c) { return warm_start_runs(c) && c.bc_source == "rule"; }
std::string dagger_off(const TrainConfig& c) {
  return warm_start_runs(c) ? "DAgger needs bc_source=rule, not '" + c.bc_source + "'" : warm_start_off(c);
}
constexpr Condition kDaggerSource{"the warm start clones the rule expert (bc_source=rule)", dagger_possible, dagger_off};
constexpr Condition kDagger{"the warm start clones the rule expert and bc_dagger_iters > 0",
                            [](const TrainConfig& c) { return dagger_possible(c) && c.bc_dagger_iters > 0; },
                            [](const TrainConfig& c) {
                              return dagger_possible(c) ? std::string("DAgger is off (bc_dagger_iters=0)") : dagger_off(c);
                            }};
bool bc_term_on(const TrainConfig& c) { return warm_start_runs(c) && c.bc_reg_lr > 0; }
std::string bc_term_off(const TrainConfig& c) {
  return warm_start_runs(c) ? std::string("the BC term is off (bc_reg_lr=0)") : warm_start_off(c);
}
constexpr Condition kBcTerm{"the BC term is on (a warm start and bc_reg_lr > 0)", bc_term_on, bc_term_off};
constexpr Condition kSelfImitation{"self-imitation is on (the BC term and sil_share > 0)",
                                   [](const TrainConfig& c) { return bc_term_on(c) && c.sil_share > 0; },
                                   [](const TrainConfig& c) {
                                     return bc_term_on(c) ? std::string("self-imitation is off (sil_share=0)") : bc_term_off(c);
                                   }};
constexpr Condition kSelfPlay{"blue = self", [](const TrainConfig& c) { return c.blue == "self"; },
                              [](const TrainConfig& c) { return "self-play is off (blue=" + c.blue + ")"; }};
constexpr Condition kEntity{"arch = entity", [](const TrainConfig& c) { return c.arch == Architecture::Entity; },
                            [](const TrainConfig&) { return std::string("entity networks are off (arch=paper)"); }};
constexpr Condition kResidual{"residual is not none", [](const TrainConfig& c) { return c.residual != Residual::None; },
                              [](const TrainConfig&) { return std::string("residual actors are off (residual=none)"); }};
constexpr Condition kBufferAuto{
    "checkpoint_buffer = auto", [](const TrainConfig& c) { return c.checkpoint_buffer == CheckpointBuffer::Auto; },
    [](const TrainConfig& c) {
      return std::string("checkpoint_buffer=") + enum_name(c.checkpoint_buffer) + " decides without a size limit";
    }};

constexpr Condition kPpo{"algo = mappo", [](const TrainConfig& c) { return c.algo == Algorithm::Mappo; },
                         [](const TrainConfig&) { return std::string("PPO is off (algo=maddpg)"); }};

constexpr Condition kLeague{"league = 1", [](const TrainConfig& c) { return c.league == 1; },
                            [](const TrainConfig&) { return std::string("the league is off (league=0)"); }};
constexpr Condition kValidation{"validate_every > 0", [](const TrainConfig& c) { return c.validate_every > 0; },
                                [](const TrainConfig&) { return std::string("validation is off (validate_every=0)"); }};

struct Field {
  const char* key;
  Member member;
  Group group;
  KeyRange range;
  const char* doc;
  const Condition* applies = nullptr;  // nullptr: always
};

// One row per key; the order is the canonical order of config.json (every run
// folder and checkpoint embeds it: rows are appended, never reordered). Defaults
// are the member initialisers of TrainConfig (train_config.h).
const std::vector<Field>& fields() {
  using G = Group;
  static const std::vector<Field> f = {
      {"variant", &TrainConfig::variant, G::Run, any(),
       "The ablation variant (paper Figure 6): which of PER, n-step returns and the BC warm start run."},
      {"blue", &TrainConfig::blue, G::Opponents, any(),
       "Blue: idle, random, rule, maddpg (learning alongside), self (snapshots of red) or a checkpoint (frozen)."},
      {"blue_curriculum", &TrainConfig::blue_curriculum, G::Opponents, any(),
       "Stages NAME:EPISODES (idle, random, rule) flown before `blue`, e.g. idle:50,random:100; empty: `blue` throughout."},
      {"self_play_every", &TrainConfig::self_play_every, G::Opponents, at_least(1),
       "Episodes between snapshots of red's actors added to the self-play pool.", &kSelfPlay},
      {"self_play_pool", &TrainConfig::self_play_pool, G::Opponents, within(1, 1000),
       "Snapshots kept; blue flies one drawn per episode round.", &kSelfPlay},
      {"episodes", &TrainConfig::episodes, G::Run, at_least(1), "Episodes of the run (paper Table 2)."},
      {"max_steps", &TrainConfig::max_steps, G::Run, at_least(1),
       "Steps per episode before truncation (paper Table 2); replaces the scenario's."},
      {"seed", &TrainConfig::seed, G::Run, any(), "Seed of the run: arenas, exploration, networks."},
      {"envs", &TrainConfig::envs, G::Run, within(1, 256), "Arenas stepped side by side (ours)."},
      {"threads", &TrainConfig::threads, G::Run, within(1, 64), "Worker threads for rollouts and agent updates (ours)."},
      {"hidden", &TrainConfig::hidden, G::Networks, within(1, 4096),
       "Width of the two hidden layers (paper 4.1: 64)."},
      {"arch", &TrainConfig::arch, G::Networks, any(),
       "paper = per-agent MLPs of the flat observation; entity = slot encoders per unit type (ours)."},
      {"entity_width", &TrainConfig::entity_width, G::Entity, within(1, 1024), "Width of the slot encoders.", &kEntity},
      {"update_agents", &TrainConfig::update_agents, G::Entity, at_least(0, "0 = every agent"),
       "Agents per unit type in one update.", &kEntity},
      {"max_memory_gb", &TrainConfig::max_memory_gb, G::Run, at_least(0, "0 = 80 % of the available memory"),
       "A run whose estimated memory exceeds this is refused before it allocates (--max-memory); ulimit -v, "
       "ulimit -d and the cgroup's memory limit apply as well."},
      {"actor_lr", &TrainConfig::actor_lr, G::Networks, above(0), "Adam learning rate of the actors (paper Table 2)."},
      {"critic_lr", &TrainConfig::critic_lr, G::Networks, above(0), "Adam learning rate of the critics (paper Table 2)."},
      {"gamma", &TrainConfig::gamma, G::Networks, above_to(0, 1), "Discount (paper Table 2); also the reward shaping's."},
      {"tau", &TrainConfig::tau, G::Networks, above_to(0, 1), "Soft target-update rate (paper Table 2)."},
      {"grad_clip", &TrainConfig::grad_clip, G::Networks, at_least(0, "0 disables clipping"),
       "Gradient norm clip (public MADDPG code: 0.5)."},
      {"logit_reg", &TrainConfig::logit_reg, G::Networks, at_least(0),
       "Weight of mean(logits^2) in the actor loss (public MADDPG code)."},
      {"gumbel_temperature", &TrainConfig::gumbel_temperature, G::Networks, above(0),
       "Temperature of the Gumbel-softmax heads (public MADDPG code: 1)."},
      {"buffer_size", &TrainConfig::buffer_size, G::Replay, zero_or_at_least("sized for the scenario", 16),
       "Replay slots; 0 = the paper's 5e5 unless they would pass 2 GiB (large teams)."},
      {"batch_size", &TrainConfig::batch_size, G::Replay, at_least(1), "Transitions per update (paper Table 2); at most buffer_size."},
      {"per_alpha", &TrainConfig::per_alpha, G::Replay, at_least(0), "Priority exponent (paper 4.1, Schaul et al.).", &kPer},
      {"per_beta0", &TrainConfig::per_beta0, G::Replay, within(0, 1),
       "Importance-sampling exponent at the start, annealed linearly to 1 over the run.", &kPer},
      {"per_eps", &TrainConfig::per_eps, G::Replay, above(0), "Added to |TD error| in a priority (paper eq. priority).", &kPer},
      {"priority_mode", &TrainConfig::priority_mode, G::Replay, any(),
       "A transition's priority over the agents' TD errors: mean or max.", &kPer},
      {"nstep", &TrainConfig::nstep, G::Nstep, within(1, 64), "Steps of the multi-step return (paper 4.1).", &kNstep},
      {"warmup_steps", &TrainConfig::warmup_steps, G::Cadence, at_least(0), "Transitions stored before the first update (ours)."},
      {"train_every", &TrainConfig::train_every, G::Cadence, at_least(1),
       "Env steps (summed over envs) between update rounds (public MADDPG code: 100)."},
      {"updates_per_round", &TrainConfig::updates_per_round, G::Cadence, at_least(1), "Gradient steps per agent in one round."},
      {"explore_noise", &TrainConfig::explore_noise, G::Exploration, at_least(0),
       "Std-dev of Gaussian noise on the tanh heads at the start."},
      {"explore_noise_final", &TrainConfig::explore_noise_final, G::Exploration, at_least(0),
       "The noise at the end of the run (annealed linearly)."},
      {"explore_random", &TrainConfig::explore_random, G::Exploration, within(0, 1),
       "Chance that a discrete head is sampled uniformly (ours)."},
      {"explore_discrete", &TrainConfig::explore_discrete, G::Exploration, within(0, 1),
       "Chance that a unit's discrete heads are sampled (Gumbel-softmax), else argmax (ours; 1 = public MADDPG code)."},
      {"bc_source", &TrainConfig::bc_source, G::WarmStart, any(),
       "The demonstrator: rule or a converged checkpoint PATH.safetensors.", &kWarmStart},
      {"bc_episodes", &TrainConfig::bc_episodes, G::WarmStart, at_least(0),
       "Demonstration episodes collected; 0 = no warm start.", &kBcVariant},
      {"bc_epochs", &TrainConfig::bc_epochs, G::WarmStart, at_least(0), "Passes over the demonstrations.", &kWarmStart},
      {"bc_batch", &TrainConfig::bc_batch, G::WarmStart, at_least(1),
       "Batch of the cloning and of the BC term.", &kWarmStart},
      {"bc_lr", &TrainConfig::bc_lr, G::WarmStart, above(0), "Adam learning rate of the cloning.", &kWarmStart},
      {"bc_min_success", &TrainConfig::bc_min_success, G::WarmStart, within(0, 1),
       "Checkpoint demonstrations kept only from episodes with at least this success (paper 2.2: 75 %).",
       &kFromCheckpoint},
      {"bc_max_steps", &TrainConfig::bc_max_steps, G::WarmStart, at_least(0),
       "Steps per demonstration episode; 0 = max_steps.", &kWarmStart},
      {"bc_dagger_iters", &TrainConfig::bc_dagger_iters, G::WarmStart, within(0, 100),
       "DAgger iterations after the first cloning: the clone flies, the rule expert labels.", &kDaggerSource},
      {"bc_dagger_episodes", &TrainConfig::bc_dagger_episodes, G::WarmStart, at_least(0),
       "Episodes per DAgger iteration.", &kDagger},
      {"bc_dagger_expert_share", &TrainConfig::bc_dagger_expert_share, G::WarmStart, within(0, 1),
       "Iteration i lets the clone fly each unit-step with probability 1 - share^i.", &kDagger},
      {"bc_checkpoint", &TrainConfig::bc_checkpoint, G::WarmStart, within(0, 1),
       "1: also checkpoint right after the warm start (episode 0 = the BC-only policy).", &kBcVariant},
      {"critic_warmup_updates", &TrainConfig::critic_warmup_updates, G::FineTuning, at_least(0),
       "Critic-only updates after the warm start (actors frozen); without one, the first online updates leave red's "
       "actors unchanged."},
      {"bc_reg_lr", &TrainConfig::bc_reg_lr, G::FineTuning, at_least(0),
       "> 0: a behaviour-cloning step on the expert's states after every update, at this rate (the BC term; not "
       "resumable).",
       &kWarmStart},
      {"bc_reg_steps", &TrainConfig::bc_reg_steps, G::FineTuning, within(1, 64), "BC-term steps after every update.",
       &kBcTerm},
      {"sil_share", &TrainConfig::sil_share, G::SelfImitation, within(0, 1),
       "Share of every BC-term batch drawn from red's own unit-steps of kept episodes.", &kBcTerm},
      {"sil_filter", &TrainConfig::sil_filter, G::SelfImitation, any(), "Which episodes are kept: win or capture.",
       &kSelfImitation},
      {"sil_capacity", &TrainConfig::sil_capacity, G::SelfImitation, at_least(1), "Unit-steps kept per agent (a ring).",
       &kSelfImitation},
      {"critic_opponent_obs", &TrainConfig::critic_opponent_obs, G::Networks, within(0, 1),
       "1: the critics also read the other side's observations (Lowe et al. 2017); actors unchanged."},
      {"residual", &TrainConfig::residual, G::ResidualActors, any(),
       "none, or the scripted expert red's actors correct: rule, rule-capture (no warm start needed)."},
      {"residual_logit", &TrainConfig::residual_logit, G::ResidualActors, above_to(0, 20),
       "Logit the expert's discrete choices get (4: about 85 % of Gumbel samples keep them).", &kResidual},
      {"reward_allocation", &TrainConfig::reward_allocation, G::Rewards, any(),
       "auto = dynamic for rainbow (paper 2.1.3), the scenario's otherwise; or scenario, individual, team, dynamic."},
      {"reward_overrides", &TrainConfig::reward_overrides, G::Rewards, any(),
       "Scenario reward weights replaced for training, as kill=5,failed_attack=0 (fields of the scenario's "
       "rewards, docs/scenario-reference.md); empty: the file's."},
      {"checkpoint_every", &TrainConfig::checkpoint_every, G::Checkpoints, at_least(1),
       "Episodes between checkpoints (and always at the end)."},
      {"keep_checkpoints", &TrainConfig::keep_checkpoints, G::Checkpoints, at_least(1),
       "Checkpoints kept; older ones are removed (the latest always kept)."},
      {"checkpoint_buffer", &TrainConfig::checkpoint_buffer, G::Checkpoints, any(),
       "Whether checkpoints include the replay buffer (bit-exact resume needs it): auto = the latest checkpoint "
       "only (older kept ones are rewritten without it), always = every kept one, never."},
      {"checkpoint_buffer_max_mb", &TrainConfig::checkpoint_buffer_max_mb, G::Checkpoints, at_least(0),
       "auto includes the buffer (in the latest checkpoint) while it is at most this big.", &kBufferAuto},
      {"algo", &TrainConfig::algo, G::Algorithm, any(),
       "maddpg = the paper's off-policy learner (variant picks its parts); mappo = on-policy PPO with a "
       "centralized value function (needs arch=entity, no warm start)."},
      {"ppo_clip", &TrainConfig::ppo_clip, G::Ppo, above_to(0, 1), "Clip epsilon of the PPO surrogate.", &kPpo},
      {"ppo_epochs", &TrainConfig::ppo_epochs, G::Ppo, within(1, 1000), "Passes over each round's rollout.", &kPpo},
      {"ppo_minibatches", &TrainConfig::ppo_minibatches, G::Ppo, within(1, 4096), "Minibatches per pass.", &kPpo},
      {"ppo_gae_lambda", &TrainConfig::ppo_gae_lambda, G::Ppo, within(0, 1), "Lambda of GAE (the discount is gamma).",
       &kPpo},
      {"ppo_entropy_coef", &TrainConfig::ppo_entropy_coef, G::Ppo, at_least(0),
       "Weight of the policy entropy (Gaussian and categorical heads).", &kPpo},
      {"ppo_value_coef", &TrainConfig::ppo_value_coef, G::Ppo, at_least(0), "Weight of the value loss.", &kPpo},
      {"ppo_value_clip", &TrainConfig::ppo_value_clip, G::Ppo, at_least(0, "0 = unclipped"),
       "Clip of the value change in the value loss (normalised units).", &kPpo},
      {"ppo_lr", &TrainConfig::ppo_lr, G::Ppo, above(0), "Adam learning rate of actors, value networks and log-std.",
       &kPpo},
      {"ppo_grad_clip", &TrainConfig::ppo_grad_clip, G::Ppo, at_least(0, "0 disables clipping"),
       "Global gradient norm clip per network (MAPPO code: 10).", &kPpo},
      {"ppo_log_std_init", &TrainConfig::ppo_log_std_init, G::Ppo, within(-5, 2),
       "Initial log-std of the Gaussian continuous heads.", &kPpo},
      {"init_from", &TrainConfig::init_from, G::Ppo, any(),
       "A checkpoint, run folder or policy file of entity networks (any team size) red starts from; a run's "
       "checkpoint also gives the value networks, log-std and value normaliser. Empty: random.", &kPpo},
      {"league", &TrainConfig::league, G::League, within(0, 1),
       "1: blue flies a league member drawn per episode (the rule expert or a snapshot of red); needs blue=rule."},
      {"league_pool_size", &TrainConfig::league_pool_size, G::League, within(1, 1000),
       "Snapshots of red kept in the league; the oldest leaves when a new one is taken.", &kLeague},
      {"league_snapshot_every", &TrainConfig::league_snapshot_every, G::League, at_least(1),
       "Episodes between snapshots of red's actors (the first at the start of the run).", &kLeague},
      {"league_pfsp_power", &TrainConfig::league_pfsp_power, G::League, within(0, 100),
       "p of PFSP's f(x) = (1 - x)^p on the learner's estimated win probability x (0 = uniform).", &kLeague},
      {"league_rule_fraction", &TrainConfig::league_rule_fraction, G::League, within(0, 1),
       "Share of episodes against the rule expert outright; the rest are drawn by PFSP over every member.",
       &kLeague},
      {"league_winrate_rate", &TrainConfig::league_winrate_rate, G::League, above_to(0, 1),
       "Step of the exponential average of the learner's score against a member (its PFSP win estimate).",
       &kLeague},
      {"league_elo_k", &TrainConfig::league_elo_k, G::League, above(0), "K factor of the Elo updates.", &kLeague},
      {"league_anchor_elo", &TrainConfig::league_anchor_elo, G::League, any(),
       "The rule expert's fixed rating (never updated); the learner starts from it, a new snapshot from the learner's.", &kLeague},
      {"validate_every", &TrainConfig::validate_every, G::Validation, at_least(0, "0 = no validation"),
       "Episodes between validations (at the first round end at or past each multiple)."},
      {"validate_missions", &TrainConfig::validate_missions, G::Validation, within(1, 100000),
       "Battles of one validation.", &kValidation},
      {"validate_seed", &TrainConfig::validate_seed, G::Validation, any(),
       "Base seed of the validation battles (episodes 0..validate_missions-1; eval's default is 12345).",
       &kValidation},
      {"validate_best", &TrainConfig::validate_best, G::Validation, any(),
       "Which validation makes checkpoints/best.safetensors: wins (win rate, then capture rate) or captures "
       "(capture rate, then win rate); equal both, the earlier.", &kValidation},
  };
  return f;
}

const Field* find_field(const std::string& key) {
  for (const auto& f : fields())
    if (key == f.key) return &f;
  return nullptr;
}

std::string unknown_key_message(const std::string& key) {
  std::string msg = "unknown config key '" + key + "'";
  auto close = close_keys(key);
  if (!close.empty()) {
    msg += " (did you mean: ";
    for (size_t i = 0; i < close.size(); ++i) msg += (i ? ", " : "") + close[i];
    msg += "?)";
  } else {
    msg += "; valid keys: ";
    const auto& keys = config_keys();
    for (size_t i = 0; i < keys.size(); ++i) msg += (i ? ", " : "") + keys[i];
  }
  return msg;
}

template <typename T>
T parse_integer(const std::string& key, const std::string& v) {
  T out{};
  const char* b = v.data();
  const char* e = v.data() + v.size();
  auto [p, ec] = std::from_chars(b, e, out);
  if (ec != std::errc() || p != e || v.empty())
    throw ConfigError("config key '" + key + "': expected an integer, got '" + v + "'");
  return out;
}

double parse_double(const std::string& key, const std::string& v) {
  // from_chars for double is available in GCC 11+; strtod keeps it portable.
  char* end = nullptr;
  double d = std::strtod(v.c_str(), &end);
  if (v.empty() || end != v.c_str() + v.size() || !std::isfinite(d))
    throw ConfigError("config key '" + key + "': expected a number, got '" + v + "'");
  return d;
}

void require(bool ok, const std::string& key, const std::string& what) {
  if (!ok) throw ConfigError("config key '" + key + "': " + what);
}

std::string format_bound(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

// ">= 1", "1..64" (integers), "(0, 1]", "0 or 1", "0 (sized for the scenario) or >= 16".
std::string range_text(const KeyRange& r, bool integer) {
  if (r.none) return "";
  std::string t;
  if (r.hi == kNoLimit)
    t = (r.lo_open ? "> " : ">= ") + format_bound(r.lo);
  else if (integer && r.lo == 0 && r.hi == 1)
    t = "0 or 1";
  else if (integer)
    t = format_bound(r.lo) + ".." + format_bound(r.hi);
  else
    t = (r.lo_open ? "(" : "[") + format_bound(r.lo) + ", " + format_bound(r.hi) + "]";
  if (r.zero) t = std::string("0 (") + r.zero + ") or " + t;
  if (r.note) t += std::string(" (") + r.note + ")";
  return t;
}

// "must be >= 1", "must be in 1..64", "must be 0 or 1".
std::string range_message(const KeyRange& r, bool integer) {
  const bool interval = r.hi != kNoLimit && !(integer && r.lo == 0 && r.hi == 1) && !r.zero;
  return std::string("must be ") + (interval ? "in " : "") + range_text(r, integer);
}

bool in_range(const KeyRange& r, double v) {
  if (r.none || (r.zero && v == 0)) return true;
  return (r.lo_open ? v > r.lo : v >= r.lo) && v <= r.hi;
}

template <typename T>
constexpr bool is_integer_key = std::is_integral_v<T>;

// What a value looks like in messages and in the reference.
template <typename T>
std::string value_text(const T& v) {
  if constexpr (std::is_same_v<T, std::string>)
    return v;
  else if constexpr (is_config_enum<T>)
    return enum_name(v);
  else
    return nlohmann::json(v).dump();
}

std::string field_value_text(const TrainConfig& c, const Field& f) {
  return std::visit([&](auto m) { return value_text(c.*m); }, f.member);
}

// The enum choices of an enum key, "" otherwise (for the reference's range column).
std::string field_choices(const Field& f) {
  return std::visit(
      [](auto m) -> std::string {
        using T = std::remove_reference_t<decltype(std::declval<TrainConfig&>().*m)>;
        if constexpr (is_config_enum<T>)
          return enum_choices<T>();
        else
          return "";
      },
      f.member);
}

// The range checks of every row, in table order.
void check_ranges(const TrainConfig& c) {
  for (const Field& f : fields())
    std::visit(
        [&](auto m) {
          using T = std::remove_reference_t<decltype(c.*m)>;
          if constexpr (std::is_arithmetic_v<T>)
            require(in_range(f.range, double(c.*m)), f.key, range_message(f.range, is_integer_key<T>));
        },
        f.member);
}

// Reads one JSON value into the member of `f`; errors name `source` and the key.
void read_json_value(TrainConfig& c, const Field& f, const nlohmann::json& v, const std::string& source) {
  const std::string key = f.key;
  std::visit(
      [&](auto m) {
        using T = std::remove_reference_t<decltype(c.*m)>;
        if constexpr (std::is_same_v<T, std::string>) {
          if (!v.is_string()) throw ConfigError(source + ": " + key + ": expected a string");
          c.*m = v.get<std::string>();
        } else if constexpr (is_config_enum<T>) {
          if (!v.is_string()) throw ConfigError(source + ": " + key + ": expected one of " + enum_choices<T>());
          try {
            c.*m = parse_enum<T>(key, v.get<std::string>());
          } catch (const ConfigError& e) {
            throw ConfigError(source + ": " + e.what());
          }
        } else if constexpr (std::is_same_v<T, double>) {
          if (!v.is_number()) throw ConfigError(source + ": " + key + ": expected a number");
          c.*m = v.get<double>();
        } else {
          if (!v.is_number_integer()) throw ConfigError(source + ": " + key + ": expected an integer");
          if constexpr (std::is_same_v<T, uint64_t>) {
            if (v.is_number_unsigned()) {
              c.*m = v.get<uint64_t>();
            } else {
              auto s = v.get<int64_t>();
              if (s < 0) throw ConfigError(source + ": " + key + ": must be >= 0");
              c.*m = uint64_t(s);
            }
          } else {
            // A JSON integer above INT64_MAX is stored unsigned: get<int64_t> would
            // wrap it to a negative number and the range check would then report
            // "must be >= 1" for 18446744073709551615.
            if (v.is_number_unsigned() && v.get<uint64_t>() > uint64_t(INT64_MAX))
              throw ConfigError(source + ": " + key + ": " + v.dump() + " is out of range");
            auto s = v.get<int64_t>();
            if constexpr (std::is_same_v<T, int>) {
              if (s < INT32_MIN || s > INT32_MAX)
                throw ConfigError(source + ": " + key + ": " + v.dump() + " is out of range");
            }
            c.*m = T(s);
          }
        }
      },
      f.member);
}

// The config's one table of names per enum (config.json and --set spell them so).
constexpr EnumName<Variant> kVariantNames[] = {{Variant::Maddpg, "maddpg"},
                                               {Variant::MaddpgPer, "maddpg+per"},
                                               {Variant::MaddpgPerNstep, "maddpg+per+nstep"},
                                               {Variant::Rainbow, "rainbow"}};
constexpr EnumName<PriorityMode> kPriorityModeNames[] = {{PriorityMode::Mean, "mean"}, {PriorityMode::Max, "max"}};
constexpr EnumName<AllocationChoice> kAllocationNames[] = {
    {AllocationChoice::Auto, "auto"},   {AllocationChoice::Scenario, "scenario"}, {AllocationChoice::Individual, "individual"},
    {AllocationChoice::Team, "team"}, {AllocationChoice::Dynamic, "dynamic"}};
constexpr EnumName<SilFilter> kSilFilterNames[] = {{SilFilter::Win, "win"}, {SilFilter::Capture, "capture"}};
// Besides none, each name is the scripted policy (sim::make_policy) the actors fly on.
constexpr EnumName<Residual> kResidualNames[] = {
    {Residual::None, "none"}, {Residual::Rule, "rule"}, {Residual::RuleCapture, "rule-capture"}};
constexpr EnumName<Architecture> kArchitectureNames[] = {{Architecture::Paper, "paper"}, {Architecture::Entity, "entity"}};
constexpr EnumName<Algorithm> kAlgorithmNames[] = {{Algorithm::Maddpg, "maddpg"}, {Algorithm::Mappo, "mappo"}};
constexpr EnumName<CheckpointBuffer> kCheckpointBufferNames[] = {
    {CheckpointBuffer::Auto, "auto"}, {CheckpointBuffer::Always, "always"}, {CheckpointBuffer::Never, "never"}};

}  // namespace

template <> std::span<const EnumName<Variant>> enum_names<Variant>() { return kVariantNames; }
template <> std::span<const EnumName<PriorityMode>> enum_names<PriorityMode>() { return kPriorityModeNames; }
template <> std::span<const EnumName<AllocationChoice>> enum_names<AllocationChoice>() { return kAllocationNames; }
template <> std::span<const EnumName<SilFilter>> enum_names<SilFilter>() { return kSilFilterNames; }
template <> std::span<const EnumName<Residual>> enum_names<Residual>() { return kResidualNames; }
template <> std::span<const EnumName<Architecture>> enum_names<Architecture>() { return kArchitectureNames; }
template <> std::span<const EnumName<Algorithm>> enum_names<Algorithm>() { return kAlgorithmNames; }
template <> std::span<const EnumName<CheckpointBuffer>> enum_names<CheckpointBuffer>() { return kCheckpointBufferNames; }

bool TrainConfig::uses_per() const { return variant != Variant::Maddpg; }
bool TrainConfig::uses_nstep() const { return variant == Variant::MaddpgPerNstep || variant == Variant::Rainbow; }
bool TrainConfig::uses_bc() const { return variant == Variant::Rainbow; }

std::string residual_expert(const TrainConfig& c) { return c.residual == Residual::None ? "" : enum_name(c.residual); }

const std::vector<std::string>& config_keys() {
  static const std::vector<std::string> keys = [] {
    std::vector<std::string> k;
    for (const auto& f : fields()) k.emplace_back(f.key);
    return k;
  }();
  return keys;
}

std::vector<std::string> close_keys(const std::string& key) {
  std::vector<std::pair<int, std::string>> scored;
  for (const auto& k : config_keys()) {
    int d = int(sim::edit_distance(key, k));
    bool sub = key.size() >= 3 && (k.find(key) != std::string::npos || key.find(k) != std::string::npos);
    if (d <= 3 || sub) scored.emplace_back(sub ? std::min(d, 1) : d, k);
  }
  std::stable_sort(scored.begin(), scored.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<std::string> out;
  for (auto& s : scored) out.push_back(s.second);
  return out;
}

void set_value(TrainConfig& c, const std::string& key, const std::string& value) {
  const Field* f = find_field(key);
  if (!f) throw ConfigError(unknown_key_message(key));
  std::visit(
      [&](auto m) {
        using T = std::remove_reference_t<decltype(c.*m)>;
        if constexpr (std::is_same_v<T, std::string>) {
          c.*m = value;
        } else if constexpr (is_config_enum<T>) {
          c.*m = parse_enum<T>(key, value);
        } else if constexpr (std::is_same_v<T, double>) {
          c.*m = parse_double(key, value);
        } else {
          c.*m = parse_integer<T>(key, value);
        }
      },
      f->member);
}

void apply_setting(TrainConfig& c, const std::string& kv) {
  auto eq = kv.find('=');
  if (eq == std::string::npos || eq == 0)
    throw ConfigError("--set expects key=value, got '" + kv + "'");
  set_value(c, kv.substr(0, eq), kv.substr(eq + 1));
}

std::string config_value_text(const TrainConfig& c, const std::string& key) {
  const Field* f = find_field(key);
  if (!f) throw ConfigError(unknown_key_message(key));
  return field_value_text(c, *f);
}

std::vector<std::string> ineffective_settings(const TrainConfig& c, const std::vector<std::string>& given) {
  const TrainConfig defaults;
  std::vector<std::string> out;
  for (const Field& f : fields()) {
    if (!f.applies || f.applies->on(c)) continue;
    const std::string value = field_value_text(c, f);
    const bool named = std::find(given.begin(), given.end(), f.key) != given.end();
    if (named || value != field_value_text(defaults, f))
      out.push_back(std::string(f.key) + "=" + value + " has no effect: " + f.applies->off(c));
  }
  return out;
}

std::string config_reference_markdown() {
  const TrainConfig defaults;
  std::string md =
      "# Training config reference\n\n"
      "Every key of a training config: `skyisle train --set KEY=VALUE`, a key of `RUN_DIR/config.json`\n"
      "(which every checkpoint embeds) and of a recipe (`recipes/*.json`, `train --recipe NAME`;\n"
      "docs/training.md \"Recipes\"). Generated from the key table in rl/train_config.cpp by\n"
      "`skyisle train --config-reference > docs/train-config-reference.md`; do not edit by hand.\n\n"
      "A key whose *applies when* is false has no effect; `train` warns when such a key is set\n"
      "(differs from its default, or is named by `--set`, a recipe, a partial `--config` file or a flag).\n";
  for (const GroupInfo& g : kGroups) {
    md += std::string("\n## ") + g.name + "\n\n" + g.doc + "\n\n";
    md += "| key | default | range | applies when | description |\n|---|---|---|---|---|\n";
    for (const Field& f : fields()) {
      if (f.group != g.group) continue;
      std::string range = field_choices(f);
      if (range.empty())
        range = std::visit(
            [&](auto m) {
              using T = std::remove_reference_t<decltype(defaults.*m)>;
              return range_text(f.range, is_integer_key<T>);
            },
            f.member);
      if (range.empty()) range = "any";
      const std::string def = field_value_text(defaults, f);
      md += std::string("| `") + f.key + "` | " + (def.empty() ? "(empty)" : "`" + def + "`") + " | " + range + " | " +
            (f.applies ? f.applies->when : "always") + " | " + f.doc + " |\n";
    }
  }
  return md;
}

namespace {
// The comma-separated items of a list key (reward_overrides, blue_curriculum),
// empty ones kept so that a stray comma is an error of its item.
std::vector<std::string> comma_items(const std::string& text) {
  std::vector<std::string> items;
  size_t at = 0;
  while (at <= text.size()) {
    const size_t comma = std::min(text.find(',', at), text.size());
    items.push_back(text.substr(at, comma - at));
    at = comma + 1;
  }
  return items;
}

// A weight reward_overrides may set: the numeric fields but shaping_gamma, which
// is always the run's gamma (the trainer sets it).
const sim::Field<sim::RewardParams>* numeric_reward_field(const std::string& name) {
  for (const auto& f : sim::reward_fields())
    if (name == f.key && name != "shaping_gamma" && std::holds_alternative<double sim::RewardParams::*>(f.member))
      return &f;
  return nullptr;
}
}  // namespace

std::vector<std::pair<std::string, double>> parse_reward_overrides(const std::string& text) {
  std::vector<std::pair<std::string, double>> out;
  if (text.empty()) return out;
  auto fail = [&](const std::string& item, const std::string& what) {
    throw ConfigError("config key 'reward_overrides': '" + item + "': " + what);
  };
  for (const std::string& item : comma_items(text)) {
    const size_t eq = item.find('=');
    if (eq == std::string::npos) fail(item, "expects FIELD=VALUE pairs separated by commas, e.g. kill=5,failed_attack=0");
    const std::string name = item.substr(0, eq);
    const sim::Field<sim::RewardParams>* f = numeric_reward_field(name);
    if (!f) {
      std::string names;
      for (const auto& g : sim::reward_fields())
        if (numeric_reward_field(g.key)) names += (names.empty() ? "" : ", ") + std::string(g.key);
      fail(item, name == "shaping_gamma" ? "shaping_gamma is the run's gamma (config key gamma)"
                                         : "no numeric reward field '" + name + "' (fields: " + names + ")");
    }
    double v = 0;
    try {
      v = parse_double("reward_overrides", item.substr(eq + 1));
    } catch (const ConfigError&) {
      fail(item, "the value must be a number");
    }
    if (v < f->range.lo || v > f->range.hi)
      fail(item, "must be in [" + format_bound(f->range.lo) + ", " + format_bound(f->range.hi) + "]");
    for (const auto& [k, old] : out)
      if (k == name) fail(item, "field '" + name + "' given twice");
    out.emplace_back(name, v);
  }
  return out;
}

void apply_reward_overrides(const std::string& text, sim::RewardParams& rewards) {
  for (const auto& [name, v] : parse_reward_overrides(text))
    rewards.*std::get<double sim::RewardParams::*>(numeric_reward_field(name)->member) = v;
}

std::vector<CurriculumStage> parse_curriculum(const std::string& text) {
  std::vector<CurriculumStage> out;
  if (text.empty()) return out;
  const std::string bad = "expects stages NAME:EPISODES separated by commas (NAME idle, random or rule), got '";
  for (const std::string& item : comma_items(text)) {
    const size_t colon = item.find(':');
    if (colon == std::string::npos) throw ConfigError("config key 'blue_curriculum' " + bad + text + "'");
    CurriculumStage st;
    st.blue = item.substr(0, colon);
    if (st.blue != "idle" && st.blue != "random" && st.blue != "rule")
      throw ConfigError("config key 'blue_curriculum': stage '" + item + "': " + bad + text + "'");
    try {
      size_t used = 0;
      st.episodes = std::stoi(item.substr(colon + 1), &used);
      if (used != item.size() - colon - 1) throw std::invalid_argument("trailing");
    } catch (const std::exception&) {
      throw ConfigError("config key 'blue_curriculum': stage '" + item + "': episodes must be an integer");
    }
    if (st.episodes < 1) throw ConfigError("config key 'blue_curriculum': stage '" + item + "': episodes must be >= 1");
    out.push_back(st);
  }
  return out;
}

const std::string& curriculum_blue(const std::vector<CurriculumStage>& stages, const std::string& final_blue,
                                   int episode) {
  int end = 0;
  for (const CurriculumStage& st : stages) {
    end += st.episodes;
    if (episode < end) return st.blue;
  }
  return final_blue;
}

void validate_config(const TrainConfig& c) {
  check_ranges(c);
  // What the table's ranges cannot say: names, and keys that refuse each other.
  parse_curriculum(c.blue_curriculum);
  parse_reward_overrides(c.reward_overrides);
  require(c.validate_best == "wins" || c.validate_best == "captures", "validate_best",
          "must be wins or captures, not '" + c.validate_best + "'");
  require(c.blue_curriculum.empty() || c.blue == "idle" || c.blue == "random" || c.blue == "rule",
          "blue_curriculum", "needs a scripted blue (idle, random or rule) after its stages, not '" + c.blue + "'");
  require(!c.blue.empty(), "blue", "must name a policy (idle, random, rule, maddpg, self) or a checkpoint");
  require(!c.bc_source.empty(), "bc_source", "must be rule or a checkpoint path");
  require(c.buffer_size == 0 || c.batch_size <= c.buffer_size, "batch_size", "must be in 1..buffer_size");
  require(c.sil_share == 0 || c.bc_reg_lr > 0, "sil_share", "needs bc_reg_lr > 0 (self-imitation is part of the BC term)");
  if (c.residual != Residual::None) {
    // The expert is the starting point: cloning it (or a BC term toward it) is
    // moot, and a blue side flying red's actors would need its own expert.
    require(c.bc_episodes == 0, "residual", "flies the expert from the start: set bc_episodes=0");
    require(c.bc_reg_lr == 0, "residual", "has no BC term: set bc_reg_lr=0");
    require(c.blue != "self", "residual", "cannot fly blue = self (blue would need an expert of its own)");
  }
  if (c.arch == Architecture::Entity) {
    // Shared per-type tensors are stepped by the MADDPG update and the warm-start
    // clone only; the per-unit imitation terms and experts during RL would move one
    // unit's copy away from its type's.
    require(c.bc_reg_lr == 0, "arch", "entity networks have no BC term: set bc_reg_lr=0");
    require(c.sil_share == 0, "arch", "entity networks have no self-imitation: set sil_share=0");
    require(c.residual == Residual::None, "arch", "entity networks have no residual actors: set residual=none");
    require(c.critic_opponent_obs == 0, "arch", "entity critics do not read the opponents' block: set critic_opponent_obs=0");
    require(c.blue != "self", "arch", "entity networks cannot fly blue = self");
  }
  if (c.league == 1) {
    // The league replaces blue: its fixed member is the rule expert, its others
    // are red's own snapshots (rl/league_opponent.h).
    require(c.blue == "rule", "league", "replaces blue and keeps the rule expert as its anchor: needs blue=rule, not '" +
                                            c.blue + "'");
    require(c.blue_curriculum.empty(), "league", "draws blue itself: set blue_curriculum empty");
  }
  if (c.algo == Algorithm::Mappo) {
    // MAPPO learns from scratch on the per-type entity networks (rl/mappo_learner.h).
    require(c.arch == Architecture::Entity, "algo", "mappo needs entity networks: set arch=entity");
    require(!c.uses_bc() || c.bc_episodes == 0, "algo",
            "mappo learns from scratch, without the behaviour-cloning warm start: set bc_episodes=0");
    require(c.residual == Residual::None, "algo", "mappo has no residual actors: set residual=none");
    require(c.blue != "maddpg", "algo",
            "mappo cannot co-train blue = maddpg (the on-policy learner sets the update cadence)");
  }
}

std::string config_to_json(const TrainConfig& c) {
  nlohmann::ordered_json j;
  j["format"] = "skyisle.train_config";
  j["version"] = 1;
  for (const auto& f : fields())
    std::visit(
        [&](auto m) {
          using T = std::remove_reference_t<decltype(c.*m)>;
          if constexpr (is_config_enum<T>)
            j[f.key] = enum_name(c.*m);
          else
            j[f.key] = c.*m;
        },
        f.member);
  return j.dump(2) + "\n";
}

void apply_config_json(TrainConfig& c, const std::string& text, const std::string& source,
                       std::vector<std::string>* given, std::string* description) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {  // syntax, or a number beyond double (1e999)
    throw ConfigError(source + ": not valid JSON: " + e.what());
  }
  if (!j.is_object()) throw ConfigError(source + ": expected a JSON object");
  for (auto it = j.begin(); it != j.end(); ++it) {
    const std::string& key = it.key();
    if (key == "format" || key == "version") continue;
    if (description && key == "description") {
      if (!it.value().is_string()) throw ConfigError(source + ": description: expected a string");
      *description = it.value().get<std::string>();
      continue;
    }
    const Field* f = find_field(key);
    if (!f) throw ConfigError(source + ": " + unknown_key_message(key));
    read_json_value(c, *f, it.value(), source);
    if (given) given->push_back(key);
  }
}

TrainConfig config_from_json(const std::string& text, const std::string& source) {
  TrainConfig c;
  apply_config_json(c, text, source);
  try {
    validate_config(c);
  } catch (const ConfigError& e) {
    throw ConfigError(source + ": " + e.what());
  }
  return c;
}

std::string read_config_text(const std::string& path, const std::string& what) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ConfigError(path + ": cannot open " + what);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

TrainConfig load_config_file(const std::string& path) { return config_from_json(read_config_text(path), path); }

}  // namespace skyisle::rl
