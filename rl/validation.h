// rl/validation.h — validation curves and the best checkpoint of a run (config
// validate_every, validate_missions, validate_seed; docs/training.md
// "Validation and the best checkpoint").
//
// Every validate_every episodes red's current actors fly greedily (tanh, argmax:
// the evaluated policy, rl/actor_policy.h) against the rule expert on the same
// validate_missions battles: mission i is episode i of base seed validate_seed
// in sim/world/episode.h's derivation (arena seed mix_seed(validate_seed, i)),
// scored with the evaluation reward table (sim::evaluation_rewards) and the
// run's max_steps. `skyisle eval` plays episodes 0..N-1 of base seed 12345 by
// default and training episodes have seeds of their own (rl/rollout.cpp), so
// validation battles are neither (unless validate_seed is set to eval's seed).
// The battles run on their own arena, networks (a copy of red's actors) and
// policies, and use no RNG of the run: a run validates without changing a byte
// of its training.
//
// The best checkpoint (better_validation): the validation with the highest win
// rate; equal win rates, the higher capture rate; equal both, the earlier one.
// With validate_best = captures the two rates swap places: a capture is the
// mission, and a learner can win by elimination while it stops capturing.
#pragma once
#include <memory>
#include <string>

#include "rl/actor_policy.h"
#include "rl/checkpoint_part.h"
#include "rl/learner.h"
#include "rl/train_config.h"
#include "sim/scenario/scenario.h"
#include "sim/world/arena.h"

namespace skyisle::rl {

struct ValidationResult {
  int episode = 0;            // training episodes done when it ran
  int missions = 0;
  int wins = 0, captures = 0;
  double mean_reward = 0;     // red's average reward (evaluation table), over the missions
  double win_rate() const { return missions ? double(wins) / double(missions) : 0.0; }
  double capture_rate() const { return missions ? double(captures) / double(missions) : 0.0; }
};

// Whether `later` replaces `best` as the best checkpoint (the rule above).
bool better_validation(const ValidationResult& later, const ValidationResult& best, bool captures_first = false);

// validation.csv of the run folder: its header and one row per validation.
const char* validation_csv_header();
std::string validation_csv_row(const ValidationResult& r);

class Validator {
 public:
  // run_scenario: the run's (max_steps resolved); red: the learner whose actors
  // are validated (ConfigError when it has none).
  Validator(const sim::Scenario& run_scenario, const TrainConfig& cfg, const Learner& red);
  ~Validator();
  // The validation of red's actors now, after `episode` training episodes.
  ValidationResult run(int episode);

 private:
  const Maddpg& red_;
  sim::Scenario scenario_;
  std::unique_ptr<sim::Arena> arena_;
  std::unique_ptr<Maddpg> nets_;
  std::unique_ptr<ActorPolicy> policy_;
  std::unique_ptr<sim::Policy> rule_;
  int missions_ = 0;
  uint64_t seed_ = 0;
};

// The best validation so far (tensor validation.best), so that a resumed run
// keeps choosing the best checkpoint by the same rule.
class BestValidation final : public CheckpointPart {
 public:
  // The rule: validate_best = captures compares capture rates first.
  void set_captures_first(bool captures_first) { captures_first_ = captures_first; }
  // Takes r when it is better (or the first); returns whether it did.
  bool offer(const ValidationResult& r);
  bool has_best() const { return has_; }
  const ValidationResult& best() const { return best_; }
  void save(SafetensorsWriter& w) const override;
  // A checkpoint of a run that did not validate yet has no tensor: no best.
  void load(const SafetensorsFile& f, const std::string& path) override;

 private:
  bool has_ = false;
  bool captures_first_ = false;
  ValidationResult best_;
};

}  // namespace skyisle::rl
