// rl/train_config.h — every hyperparameter of a training run, with the paper's
// Table 2 values as defaults, a JSON form (RUN_DIR/config.json) and the
// `--set key=value` overrides of `skyisle train`. Where the paper is silent the
// defaults follow the public MADDPG code (Lowe et al. 2017: gradient clip 0.5,
// logit regulariser 1e-3) or are ours and say so.
//
// rl/train_config.cpp holds the one table of keys: each row gives a key's member,
// group, range, one-line doc and the condition under which it has an effect.
// --set, the JSON reader and writer, the range checks, the "did you mean"
// suggestions, the warnings about keys that have no effect and the generated
// docs/train-config-reference.md all walk it, so adding a key is one member here
// plus one row there (and its use).
#pragma once
#include <cstdint>
#include <span>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "rl/network.h"
#include "rl/prioritized_replay.h"
#include "sim/scenario/scenario.h"

namespace skyisle::rl {

class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The paper's ablation (section 4, Figure 6): one switch picks the components.
enum class Variant : uint8_t { Maddpg, MaddpgPer, MaddpgPerNstep, Rainbow };
// Reward allocation of the learning side: auto = dynamic for rainbow (paper
// 2.1.3), the scenario's own otherwise; scenario = always the scenario's.
enum class AllocationChoice : uint8_t { Auto, Scenario, Individual, Team, Dynamic };
// Which episodes self-imitation keeps (docs/training.md).
enum class SilFilter : uint8_t { Win, Capture };
// The expert residual actors correct (docs/training.md "Residual on the expert").
enum class Residual : uint8_t { None, Rule, RuleCapture };
// Whether checkpoints include the replay buffer (bit-exact resume needs it).
enum class CheckpointBuffer : uint8_t { Auto, Always, Never };
// The learning algorithm of red (rl/learner.h): the paper's Rainbow-MADDPG
// (off-policy, replay) or MAPPO (on-policy PPO with a centralized value
// function, Yu et al. 2022; rl/mappo_learner.h).
enum class Algorithm : uint8_t { Maddpg, Mappo };

// The config's one table of names per enum (config.json and --set spell them so).
template <typename E>
struct EnumName {
  E value;
  const char* name;
};
template <typename E>
std::span<const EnumName<E>> enum_names();
template <> std::span<const EnumName<Variant>> enum_names<Variant>();
template <> std::span<const EnumName<PriorityMode>> enum_names<PriorityMode>();
template <> std::span<const EnumName<AllocationChoice>> enum_names<AllocationChoice>();
template <> std::span<const EnumName<SilFilter>> enum_names<SilFilter>();
template <> std::span<const EnumName<CheckpointBuffer>> enum_names<CheckpointBuffer>();
template <> std::span<const EnumName<Residual>> enum_names<Residual>();
template <> std::span<const EnumName<Architecture>> enum_names<Architecture>();
template <> std::span<const EnumName<Algorithm>> enum_names<Algorithm>();

template <typename E>
const char* enum_name(E v) {
  for (const EnumName<E>& n : enum_names<E>())
    if (n.value == v) return n.name;
  return "?";
}
// "a, b or c": the valid names, for error messages.
template <typename E>
std::string enum_choices() {
  std::string out;
  const auto names = enum_names<E>();
  for (size_t i = 0; i < names.size(); ++i)
    out += std::string(i == 0 ? "" : i + 1 == names.size() ? " or " : ", ") + names[i].name;
  return out;
}
// Throws ConfigError "config key 'KEY': must be a, b or c, got 'x'".
template <typename E>
E parse_enum(const std::string& key, const std::string& text) {
  for (const EnumName<E>& n : enum_names<E>())
    if (text == n.name) return n.value;
  throw ConfigError("config key '" + key + "': must be " + enum_choices<E>() + ", got '" + text + "'");
}
inline const char* variant_name(Variant v) { return enum_name(v); }
// Throws ConfigError listing the valid names.
inline Variant parse_variant(const std::string& s) { return parse_enum<Variant>("variant", s); }

struct TrainConfig {
  // --- run shape (paper Table 2) ---
  Variant variant = Variant::Rainbow;  // maddpg | maddpg+per | maddpg+per+nstep | rainbow
  std::string blue = "rule";        // idle | random | rule | maddpg | self | PATH.safetensors (frozen)
  // blue = self (ours; docs/training.md): blue flies frozen snapshots of red's own
  // actors (the side-symmetric frame), one drawn per episode round from a pool of
  // the last self_play_pool snapshots, one taken every self_play_every episodes
  // (the first right after the warm start).
  int self_play_every = 20;
  int self_play_pool = 5;
  // Opponent curriculum (ours; docs/training.md): "idle:50,random:100" flies the
  // first 50 episodes against idle, the next 100 against random, then `blue`
  // (which must then be a scripted policy). Empty: `blue` throughout.
  std::string blue_curriculum;
  int episodes = 100;               // paper Table 2
  int max_steps = 13000;            // paper Table 2 (steps per episode; truncation)
  uint64_t seed = 1;
  int envs = 2;                     // arenas stepped side by side (ours)
  int threads = 2;                  // worker threads for rollouts and agent updates (ours)
  // --- networks and optimisation (paper Table 2; section 4.1: two hidden layers of 64) ---
  int hidden = 64;
  // Networks (docs/training.md "Entity networks"): paper = per-agent MLPs of the
  // flat observation (paper 4.2); entity = slot encoders with pooling, one set per
  // unit type, whose size does not grow with the team (ours).
  Architecture arch = Architecture::Paper;
  int entity_width = 32;            // entity networks: width of the slot encoders (ours)
  int update_agents = 0;            // entity networks: agents per type per update, 0 = all (ours)
  // A run whose estimated memory exceeds this many GB is refused before it
  // allocates; 0 = 80 % of the memory the machine has available (ours). It stands
  // in for the available memory only: RLIMIT_AS, RLIMIT_DATA and the cgroup's
  // limit still apply (rl/memory_limit.h).
  double max_memory_gb = 0;
  double actor_lr = 1e-4;
  double critic_lr = 1e-3;
  double gamma = 0.95;
  double tau = 0.01;
  double grad_clip = 0.5;           // public MADDPG code: clip_by_norm 0.5
  double logit_reg = 1e-3;          // public MADDPG code: 1e-3 * mean(logits^2)
  double gumbel_temperature = 1.0;  // public MADDPG code samples Gumbel-softmax at T = 1
  // --- replay (paper Table 2 and section 2.2) ---
  // Replay slots; 0 = sized for the scenario when the run starts: the paper's 5e5
  // (Table 2) unless its slots need more than 2 GiB (large teams; rl/memory_plan.cpp).
  int64_t buffer_size = 0;
  int batch_size = 256;
  double per_alpha = 0.6;           // paper 4.1 (Schaul et al.)
  double per_beta0 = 0.4;           // IS exponent, annealed linearly to 1 over the run
  double per_eps = 1e-6;            // paper eq. priority (|delta| + eps)
  PriorityMode priority_mode = PriorityMode::Mean;  // global priority over agents' TD errors: mean | max
  int nstep = 3;                    // paper 4.1 (Hessel et al.); used by the *nstep variants
  // --- cadence (public MADDPG code trains every 100 steps after a warm-up) ---
  int warmup_steps = 1024;          // ours: transitions stored before the first update
  int train_every = 100;            // env steps (summed over envs) between update rounds
  int updates_per_round = 1;        // gradient steps per agent in one round
  // --- exploration ---
  double explore_noise = 0.2;       // std-dev of Gaussian noise on the tanh heads
  double explore_noise_final = 0.05;// linearly annealed to this over the run
  double explore_random = 0.0;      // chance a discrete head is sampled uniformly (ours)
  // Chance that a unit's discrete heads are sampled (Gumbel-softmax) in a training
  // rollout step; otherwise they take the actor's argmax, as in evaluation (ours;
  // 1 = always sampled, the public MADDPG code; docs/training.md).
  double explore_discrete = 1.0;
  // --- behaviour cloning warm start (paper 2.2 (3); rainbow variant only) ---
  std::string bc_source = "rule";   // rule | PATH.safetensors (a converged checkpoint)
  int bc_episodes = 8;              // demonstration episodes collected
  int bc_epochs = 30;               // passes over the demonstrations
  int bc_batch = 256;
  double bc_lr = 1e-3;
  double bc_min_success = 0.75;     // paper 2.2: keep checkpoint episodes with success >= 75 %
  int bc_max_steps = 0;             // steps per demonstration episode; 0 = max_steps
  // DAgger after the first cloning (docs/training.md): iteration i lets the clone
  // fly each unit-step with probability 1 - share^i, the rule expert labels every
  // state, the samples are aggregated and the actors re-trained (rule source only).
  int bc_dagger_iters = 0;
  int bc_dagger_episodes = 8;       // episodes per DAgger iteration
  double bc_dagger_expert_share = 0.5;
  int bc_checkpoint = 0;            // 1: also checkpoint right after the warm start (episode 0 = the BC-only policy)
  // RL fine-tuning near the clone (docs/training.md; DAPG, Rajeswaran et al. 2018;
  // TD3+BC, Fujimoto & Gu 2021), both ours and off by default:
  // critic-only updates on the demonstration transitions right after the warm
  // start (actors frozen), so the actor never follows an untrained critic;
  // without a warm start (residual actors), the first this many online updates
  // leave red's actors unchanged instead;
  int critic_warmup_updates = 0;
  // > 0: after every MADDPG update, one behaviour-cloning step of every actor on a
  // random bc_batch of the warm start's expert-labelled states, with its own Adam
  // at this learning rate (an interleaved BC term in the actor loss). Not resumable.
  double bc_reg_lr = 0.0;
  int bc_reg_steps = 1;             // BC-term steps after every MADDPG update (ours)
  // Self-imitation in the BC term (docs/training.md; Oh et al. 2018): > 0 keeps the
  // learner's own unit-steps of won episodes and draws this share of every BC-term
  // batch from them (needs bc_reg_lr > 0). sil_filter: which episodes count,
  // win | capture; sil_capacity: unit-steps kept per agent (a ring).
  double sil_share = 0.0;
  SilFilter sil_filter = SilFilter::Win;
  int sil_capacity = 50000;
  // Critics that see the opponents (docs/training.md; Lowe et al. 2017 give
  // competitive critics every agent's observation): 1 appends the other side's
  // observations to every replay row, read by the critics only. Actors, and so
  // the exported policies, are unchanged.
  int critic_opponent_obs = 0;
  // Residual actors (docs/training.md; Silver et al. 2018): rule = red's actors
  // learn a correction on top of the rule expert, which flies beside them and
  // whose action ends every observation; the policy starts as the expert (no
  // behaviour cloning needed). residual_logit: the logit the expert's discrete
  // choices get (4: about 85 % of Gumbel samples at temperature 1 keep them).
  // rule-capture: the same on the rule expert with its capture doctrine
  // (sim/policy/policy_rule.h RuleParams::secure_objective).
  Residual residual = Residual::None;
  double residual_logit = 4.0;
  // --- reward allocation: auto = dynamic for rainbow (paper 2.1.3), the scenario's otherwise ---
  AllocationChoice reward_allocation = AllocationChoice::Auto;  // auto | scenario | individual | team | dynamic
  // Weights of the scenario's reward table replaced for training, as
  // "kill=5,failed_attack=0" (any numeric field of the scenario's `rewards`;
  // docs/training.md "From scratch"); "" keeps the file's. The checkpoint embeds
  // the scenario as trained.
  std::string reward_overrides;
  // --- checkpoints ---
  int checkpoint_every = 10;        // episodes between checkpoints (and always at the end)
  int keep_checkpoints = 3;         // older ckpt_*.safetensors are removed (latest kept)
  CheckpointBuffer checkpoint_buffer = CheckpointBuffer::Auto;  // auto | always | never: include the replay buffer
  int checkpoint_buffer_max_mb = 1024;     // auto: include it while it is at most this big
  // --- algorithm (rl/learner.h) and MAPPO's PPO settings (rl/mappo_learner.h; ours,
  //     defaults from Yu et al. 2022, appendix, except where noted) ---
  Algorithm algo = Algorithm::Maddpg;
  double ppo_clip = 0.2;            // surrogate clip epsilon
  int ppo_epochs = 5;               // passes over the round's rollout
  int ppo_minibatches = 2;          // minibatches per pass
  double ppo_gae_lambda = 0.95;     // GAE lambda (gamma is `gamma`)
  double ppo_entropy_coef = 0.01;
  double ppo_value_coef = 1.0;
  double ppo_value_clip = 0.2;      // 0: unclipped value loss
  double ppo_lr = 5e-4;             // Adam rate of actors, value networks and log-std
  double ppo_grad_clip = 10.0;      // global gradient norm per network (MAPPO code: 10)
  double ppo_log_std_init = -0.5;   // initial log-std of the Gaussian heads (ours)
  // A checkpoint (or run folder, or policy file) of entity networks red's MAPPO
  // networks start from instead of a random initialisation: a curriculum over
  // team sizes (docs/training.md "From scratch"), e.g. a 7v7 run from a 5v5 run
  // that learned from scratch. "" = random. Read once, at the start of a run.
  std::string init_from;
  // --- league of opponents (rl/league.h; docs/training.md "League"; ours after
  //     AlphaStar's prioritized fictitious self-play, Vinyals et al. 2019) ---
  // league = 1: blue flies, per episode, a member drawn from the league: the rule
  // expert (a fixed member, its Elo the anchor) and up to league_pool_size
  // snapshots of red's actors, one taken every league_snapshot_every episodes.
  // With probability league_rule_fraction the rule expert, else PFSP: member m
  // with weight (1 - p_m)^league_pfsp_power, p_m the learner's estimated win
  // probability against m (an exponential average of its scores, step
  // league_winrate_rate). Elo ratings with K = league_elo_k.
  int league = 0;
  int league_pool_size = 8;
  int league_snapshot_every = 20;
  double league_pfsp_power = 2.0;
  double league_rule_fraction = 0.2;
  double league_winrate_rate = 0.1;
  double league_elo_k = 32.0;
  double league_anchor_elo = 1000.0;
  // --- validation (rl/validation.h; docs/training.md "Validation and the best
  //     checkpoint") --- every validate_every episodes (0 = never) red's current
  // actors fly greedily against the rule expert on validate_missions battles,
  // episodes 0..validate_missions-1 of base seed validate_seed (sim/world/episode.h);
  // validation.csv gets a row and checkpoints/best.safetensors the best state.
  int validate_every = 0;
  int validate_missions = 10;
  uint64_t validate_seed = 271828;
  // Which validation makes best.safetensors: wins = the highest win rate, then
  // capture rate; captures = the highest capture rate, then win rate (equal
  // both: the earlier).
  std::string validate_best = "wins";

  bool uses_per() const;
  bool uses_nstep() const;
  bool uses_bc() const;
  int effective_nstep() const { return uses_nstep() ? nstep : 1; }
};

// Key names accepted by --set and the JSON form, in their canonical order.
const std::vector<std::string>& config_keys();

// The expert red's residual actors fly on, as a scripted policy name
// (sim::make_policy): "rule", "rule-capture", or "" without residual actors.
// The one reading of the `residual` key (docs/training.md "Residual on the expert").
std::string residual_expert(const TrainConfig& c);

// The value of `key` as --set spells it (numbers as config.json writes them,
// enums by name, strings as they are); throws ConfigError for an unknown key.
std::string config_value_text(const TrainConfig& c, const std::string& key);

// "KEY=VALUE has no effect: WHY" for every key whose condition (the "applies
// when" column of docs/train-config-reference.md) is false while the key is set:
// its value differs from the default or the key is in `given` (named by --set,
// a recipe, a partial --config file or a flag). Not errors: `train` prints them
// as warnings.
std::vector<std::string> ineffective_settings(const TrainConfig& c, const std::vector<std::string>& given);

// docs/train-config-reference.md: every key by group, with its default, range,
// condition and doc (`skyisle train --config-reference`).
std::string config_reference_markdown();

// Applies "key=value"; throws ConfigError for an unknown key (with close matches)
// or a value of the wrong type or range.
void apply_setting(TrainConfig& c, const std::string& key_equals_value);
void set_value(TrainConfig& c, const std::string& key, const std::string& value);

// Range and enumeration checks of the whole config; throws ConfigError naming the key.
void validate_config(const TrainConfig& c);

// reward_overrides as (field, value) pairs, each a numeric field of the
// scenario's rewards within its range; throws ConfigError naming the key.
std::vector<std::pair<std::string, double>> parse_reward_overrides(const std::string& text);
// The scenario's reward table with reward_overrides applied.
void apply_reward_overrides(const std::string& text, sim::RewardParams& rewards);

// blue_curriculum as stages; throws ConfigError naming the key.
struct CurriculumStage {
  std::string blue;
  int episodes = 0;
};
std::vector<CurriculumStage> parse_curriculum(const std::string& text);
// The scripted blue policy of episode `episode` (0-based) under that curriculum.
const std::string& curriculum_blue(const std::vector<CurriculumStage>& stages, const std::string& final_blue,
                                   int episode);

std::string config_to_json(const TrainConfig& c);   // canonical, every key
// Parses a JSON object; unknown keys and wrong types are errors naming `source`.
TrainConfig config_from_json(const std::string& text, const std::string& source);
TrainConfig load_config_file(const std::string& path);
// The text of a config or recipe file; throws ConfigError "PATH: cannot open WHAT".
std::string read_config_text(const std::string& path, const std::string& what = "config file");
// Sets the keys present in the JSON object `text` on `c` (a partial config is
// fine: the other keys keep their values), without validating the result; the
// keys set are appended to `given` when it is not null. With `description` not
// null a top-level string "description" is accepted and stored there (a
// recipe's, rl/train_recipe.h). Errors name `source` and the key.
void apply_config_json(TrainConfig& c, const std::string& text, const std::string& source,
                       std::vector<std::string>* given = nullptr, std::string* description = nullptr);

// Keys within edit distance 3 or sharing a substring with `key` (for messages).
std::vector<std::string> close_keys(const std::string& key);

}  // namespace skyisle::rl
