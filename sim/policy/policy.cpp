// sim/policy/policy.cpp — the policy factory and the two trivial policies.
//  idle:   every head zero — no turn, hold speed, radar OFF, jammer off, no
//          attack. Radar off makes it a passive target: it neither sees nor
//          shoots, which is what a "do nothing" baseline should mean.
//  random: its own Rng; continuous heads uniform in [-1, 1], every discrete
//          head uniform over its choices (radar 0..K, jammer 0..K+1 and attack
//          0..N_enemy for fighters; recon have no jammer or weapon).
// The rule-based expert lives in policy_rule.cpp.
#include "sim/policy/policy.h"

#include "sim/policy/policy_rule.h"

namespace skyisle::sim {

namespace {

class IdlePolicy final : public Policy {
 public:
  const char* name() const override { return "idle"; }
  void reset(const Arena&, int, uint64_t) override {}
  void act(const Arena&, int, std::span<UavAction> out) override {
    for (UavAction& a : out) a = UavAction{};
  }
};

class RandomPolicy final : public Policy {
 public:
  const char* name() const override { return "random"; }
  void reset(const Arena& arena, int team, uint64_t seed) override {
    rng_.seed(seed, 0x72616e64ULL + uint64_t(team));  // "rand" stream per side
    layout_ = arena.action_layout(team);
  }
  void act(const Arena& arena, int team, std::span<UavAction> out) override {
    const WorldState& w = arena.state();
    for (size_t i = 0; i < out.size(); ++i) {
      const bool fighter = int(i) < w.team_size[team] && w.uav(team, int(i)).type == UavType::Fighter;
      out[i] = random_uav_action(rng_, layout_, fighter);
    }
  }

 private:
  Rng rng_;
  ActionLayout layout_;
};

}  // namespace

std::unique_ptr<Policy> make_policy(const std::string& name) {
  if (name == "idle") return std::make_unique<IdlePolicy>();
  if (name == "random") return std::make_unique<RandomPolicy>();
  if (name == "rule") return std::make_unique<RulePolicy>();
  if (name == "rule-capture") {
    RuleParams p;
    p.secure_objective = true;
    return std::make_unique<RulePolicy>(p);
  }
  return nullptr;
}

const char* scripted_policy_names() { return "idle, random, rule, rule-capture"; }

}  // namespace skyisle::sim
