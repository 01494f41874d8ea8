// rl/validation.cpp — see validation.h.
#include "rl/validation.h"

#include <algorithm>
#include <cstdio>

#include "rl/opponents.h"
#include "sim/world/episode.h"

namespace skyisle::rl {

bool better_validation(const ValidationResult& later, const ValidationResult& best, bool captures_first) {
  // Rates compared as exact fractions (a / m vs b / n as a n vs b m): no rounding decides.
  const auto cmp = [](int a, int m, int b, int n) {
    const long long l = (long long)a * n, r = (long long)b * m;
    return l < r ? -1 : l > r ? 1 : 0;
  };
  const int w = cmp(later.wins, later.missions, best.wins, best.missions);
  const int c = cmp(later.captures, later.missions, best.captures, best.missions);
  const int first = captures_first ? c : w, second = captures_first ? w : c;
  if (first != 0) return first > 0;
  return second > 0;
}

const char* validation_csv_header() { return "episode,missions,win_rate,capture_rate,avg_reward\n"; }

std::string validation_csv_row(const ValidationResult& r) {
  char buf[160];
  std::snprintf(buf, sizeof buf, "%d,%d,%.6f,%.6f,%.6f\n", r.episode, r.missions, r.win_rate(), r.capture_rate(),
                r.mean_reward);
  return buf;
}

namespace {
const Maddpg& validated_actors(const Learner& red) {
  if (!red.actor_networks())
    throw ConfigError("config key 'validate_every': validation needs a learner with MADDPG-layout actors");
  return *red.actor_networks();
}
}  // namespace

Validator::Validator(const sim::Scenario& run_scenario, const TrainConfig& cfg, const Learner& red)
    : red_(validated_actors(red)), scenario_(run_scenario), missions_(cfg.validate_missions), seed_(cfg.validate_seed) {
  scenario_.rewards = sim::evaluation_rewards(scenario_.rewards);  // eval's definition of the reward
  arena_ = std::make_unique<sim::Arena>(scenario_);
  nets_ = snapshot_networks(cfg, red.spec(), std::max(1, arena_->team_size(0)), sim::mix_seed(cfg.seed, 505), nullptr);
  policy_ = std::make_unique<ActorPolicy>(*nets_, red.spec(), "validation");
  rule_ = sim::make_policy("rule");
}

Validator::~Validator() = default;

ValidationResult Validator::run(int episode) {
  load_actor_snapshot(actor_snapshot(red_), *nets_);
  ValidationResult r;
  r.episode = episode;
  r.missions = missions_;
  double reward = 0;
  for (int i = 0; i < missions_; ++i) {
    const sim::EpisodeResult e = sim::run_episode(*arena_, *policy_, *rule_, sim::episode_seeds(seed_, uint64_t(i)));
    r.wins += e.metrics[0].outcome == sim::Outcome::Win;
    r.captures += e.metrics[0].captured;
    reward += e.metrics[0].average_reward;
  }
  r.mean_reward = missions_ ? reward / missions_ : 0.0;
  return r;
}

bool BestValidation::offer(const ValidationResult& r) {
  if (has_ && !better_validation(r, best_, captures_first_)) return false;
  best_ = r;
  has_ = true;
  return true;
}

// validation.best [episode, missions, wins, captures] (I64) and validation.best_reward [1] (F64).
void BestValidation::save(SafetensorsWriter& w) const {
  if (!has_) return;
  const int64_t v[4] = {best_.episode, best_.missions, best_.wins, best_.captures};
  w.add_i64("validation.best", {4}, v);
  w.add_f64("validation.best_reward", {1}, &best_.mean_reward);
}

void BestValidation::load(const SafetensorsFile& f, const std::string&) {
  has_ = f.contains("validation.best");
  best_ = {};
  if (!has_) return;
  int64_t v[4];
  f.read_i64("validation.best", {4}, v);
  f.read_f64("validation.best_reward", {1}, &best_.mean_reward);
  best_.episode = int(v[0]);
  best_.missions = int(v[1]);
  best_.wins = int(v[2]);
  best_.captures = int(v[3]);
}

}  // namespace skyisle::rl
