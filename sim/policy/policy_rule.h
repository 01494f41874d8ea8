// sim/policy/policy_rule.h — the rule-based expert of paper 3.3 (README "Rule-based
// expert"): attack assignment with caps, tracking by the nearest free fighter,
// recon guidance, hopping radars, jamming from the order-2 frequency model,
// evasion from two-step heading estimates, and holding the objective island.
// It sees its own units in WorldState and enemies only through
// WorldState::tracks[team], this team's events (its kills and hits) and the
// scenario (team composition and unit parameters are public knowledge).
#pragma once
#include <vector>

#include "sim/policy/frequency_predictor.h"
#include "sim/scenario/geometry.h"
#include "sim/policy/policy.h"
#include "sim/policy/steering.h"
#include "sim/policy/target_assignment.h"

namespace skyisle::sim {

struct RuleParams {
  int max_trackers = 2;          // trackers per enemy (paper 3.3 (1) cap)
  int max_shooters_cap = 3;      // upper bound of the per-target shooter cap
  double standoff_margin = 15;   // u outside an enemy's radar range to hold at
  double evade_margin = 10;      // u added to an enemy's radar range to count as a threat
  int evade_lookahead = 3;       // steps of projected tracks for evasion (paper 3.3 (3))
  int memory_steps = 40;         // steps a lost enemy stays in memory for tracking
  double edge_margin = 45;       // u from the map wall where avoidance starts
  double terrain_margin = 35;    // u from solid islands where avoidance starts
  double recon_lead = 60;        // u recon advance ahead of the fighters when nothing is known
  double recon_spread = 45;      // u lateral offset between the two recon (wider picture)
  double rally_spread = 70;      // u: rally point offset range (mixed strategy, +-)
  double min_advance_speed = 0.75;  // fraction of max speed, lower end of the mixed strategy
  // Keep the frequency model between episodes (rule radars of an opponent keep
  // their pattern only within an episode here, so the default forgets).
  bool keep_frequency_model = false;
  // Capture doctrine (the `rule-capture` policy). Capture needs capture_steps
  // held steps with an enemy still alive, and a battle ends when one side is
  // eliminated, so an expert that shoots every enemy it sees wins only by
  // elimination. With the doctrine the island is the mission: while we
  // outnumber the enemy its last recon is not attacked, and once no enemy
  // fighter is left no recon is. The fighters, free of tracks, hold the
  // island; the jammers go off (a jammed recon is blind to our fighters and
  // blunders into the zone); a recon inside only freezes capture progress.
  // Recon are not spared from the start: they are the enemy fighters' eyes
  // (sparing both loses most battles). Off: the paper 3.3 expert.
  bool secure_objective = false;
};

// What the team remembers of one enemy slot.
struct EnemyMemory {
  bool known = false;            // alive and seen within memory_steps
  bool dead = false;             // our kill event or its Destroyed event
  bool recon = false;            // from the scenario's team composition
  Vec2 pos{};                    // last observed position
  Vec2 vel{};                    // u/step, from two consecutive observations
  bool vel_from_track = false;   // true when only Track::heading gave the direction
  int last_seen = -1;            // observation step of pos
  double damage = 0;             // damage our hits dealt
};

class RulePolicy : public Policy {
 public:
  explicit RulePolicy(RuleParams p = {});
  const char* name() const override { return p_.secure_objective ? "rule-capture" : "rule"; }
  void reset(const Arena& arena, int team, uint64_t seed) override;
  void act(const Arena& arena, int team, std::span<UavAction> out) override;

  // The same on a scenario and a world state directly (tests use hand-made
  // WorldStates; Arena versions forward here).
  void reset(const Scenario& s, int team, uint64_t seed);
  void act(const Scenario& s, const WorldState& w, int team, std::span<UavAction> out);

  const RuleParams& params() const { return p_; }
  const FrequencyPredictor& frequency_model() const { return model_; }
  const EmitterHistory& emitter(int enemy) const { return history_[size_t(enemy)]; }
  const EnemyMemory& memory(int enemy) const { return enemies_[size_t(enemy)]; }
  const Assignment& last_assignment() const { return assignment_; }
  // Radar frequency (1..K) this policy's unit uses at `step` (paper 3.3 hop pattern).
  int radar_frequency(int unit, int step) const;

 private:
  RuleParams p_;
  Rng rng_;
  int team_ = 0;
  int n_own_ = 0, n_enemy_ = 0;
  bool models_sized_ = false;
  std::vector<int> hop_sequence_;         // a permutation of 1..K (per episode)
  FrequencyPredictor model_;
  std::vector<EmitterHistory> history_;   // per enemy slot
  std::vector<EnemyMemory> enemies_;      // per enemy slot
  std::vector<Polygon> solids_;           // solid island outlines
  Vec2 hold_point_{};                     // objective centre (or map centre)
  Vec2 enemy_spawn_{};
  // Mixed strategy (drawn per episode from the policy's Rng): where the fighters
  // rally on the way to the island and how fast they advance before contact.
  // Spawns are mirror images (paper 4.3), so a deterministic expert against
  // itself would otherwise meet its mirror image and trade unit for unit.
  Vec2 rally_offset_{};
  double advance_speed_ = 1.0;            // fraction of max speed before contact
  bool has_objective_ = false;
  int hop_period_ = 8;
  bool ew_enabled_ = true;
  int last_event_step_ = -1;

  TargetAssigner assigner_;
  Assignment assignment_;
  std::vector<AssignShooter> shooters_;   // per own slot (recon inactive)
  std::vector<AssignTarget> targets_;     // per enemy slot
  std::vector<Vec2> projected_;           // per enemy: position estimate now

  void update_memory(const Scenario& s, const WorldState& w);
  void choose_jammer(const Scenario& s, const WorldState& w, int unit, UavAction& a) const;
  // Counts of the team and of the remembered enemies, the same for every unit
  // of one step: computed once per act() (the per-unit loop stays O(N)).
  struct TeamTotals {
    int own_alive = 0, own_recon_alive = 0, fighters = 0, armed = 0;
    Vec2 fighter_centroid{0, 0};   // of alive fighters (valid when fighters > 0)
    int enemy_alive = 0, enemy_known = 0, enemy_fighters = 0, enemy_recon = 0;
  };
  TeamTotals team_totals(const WorldState& w) const;
  Vec2 movement(const Scenario& s, const WorldState& w, const TeamTotals& totals, int unit,
                double* speed) const;
  double enemy_radar_range(const Scenario& s, int enemy) const;
};

}  // namespace skyisle::sim
