// sim/scenario/scenario.h — the constant model of a battle (MuJoCo's mjModel idea): every
// parameter of the world (docs/scenario-reference.md) with its default, so a
// caller names only what differs. A Scenario never changes during an episode;
// the Arena's WorldState does.
// JSON names: scenario_json.cpp; angles are `*_deg` there, radians here.
#pragma once
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "sim/world/types.h"

namespace skyisle::sim {

// Enum names (JSON, editor, docs) live beside their enums: names[int(value)].
using EnumNames = std::span<const char* const>;

enum class IslandShape : uint8_t { Ellipse, Rectangle, Triangle, Polygon };
inline constexpr const char* kIslandShapeNames[] = {"ellipse", "rectangle", "triangle", "polygon"};

struct Island {
  std::string name;                 // optional label, shown in the editor
  IslandShape shape = IslandShape::Ellipse;
  Vec2 center{400.0, 250.0};
  Vec2 size{160.0, 100.0};          // (w, h) of the primitive before rotation
  double rotation = 0.0;            // rad (JSON rotation_deg)
  double quasi = 0.0;               // 0..0.3 radial jitter (paper 4.3 quasi shapes)
  uint64_t quasi_seed = 1;          // seeds the jitter so the outline is reproducible
  std::vector<Vec2> vertices;       // shape == Polygon: absolute map coords, CCW, simple
  bool objective = false;           // capture zone (a Box2D sensor)
  bool solid = false;               // terrain a UAV crashes into
  bool blocks_sight = false;        // solid island cuts radar line of sight
};

struct UavTypeParams {
  double max_speed = 6.0;           // u/step (paper Table 3)
  double min_speed = 2.0;           // u/step (ours: fixed-wing stall floor)
  double hit_points = 100.0;        // paper Table 3
  double max_turn = 0.26;           // rad/step at full bank (paper Table 3, MACA-2D turn_range)
  double radar_range = 70.0;        // u (paper Table 4: fighter 70, recon 100)
};

struct FlightParams {
  double max_roll = deg_to_rad(30.0);      // paper 3.2: -30 deg < roll < 30 deg
  double max_roll_rate = deg_to_rad(15.0); // rad/step at roll-rate command 1 (ours)
  double max_accel = 0.5;                  // u/step^2 at thrust command 1 (ours)
};

struct CombatParams {
  double damage = 100.0;            // paper Table 4
  double weapon_range = 150.0;      // u, paper Table 4
  double attack_cone = kPi;         // rad half-angle, paper Table 4 (180 deg: all around)
  double hit_probability = 1.0;     // paper Table 4 (attack percent)
  // Paper Table 3 "attack deviation" 1. Ours: range falloff exponent of the hit
  // chance, p = hit_probability * exp(-(aim_bias - 1) * d / weapon_range);
  // 1 means no falloff (the paper's setting).
  double aim_bias = 1.0;
  int missiles = 4;                 // per fighter (ours; MaCA: 2 long + 4 short)
  int cooldown_steps = 5;           // steps between shots of one fighter
  int missile_delay_steps = 0;      // MaCA resolves after 4-10 steps; 0 = instant
  bool uav_collisions = false;      // UAV-UAV collisions (off by default)
};

struct EwParams {
  bool enabled = true;              // MaCA electronic warfare; switchable
  int frequencies = 10;             // K frequency points
  double jam_range = 120.0;         // u
  double jam_sector = deg_to_rad(30.0); // rad half-angle of the jam sector
  double spot_factor = 0.4;         // radar range multiplier when spot-jammed on its frequency
  double barrage_factor = 0.7;      // radar range multiplier under barrage jamming
  double passive_range = 200.0;     // u: jammer receivers sense bearing+frequency of radars within
  int hop_period = 8;               // steps between frequency hops of rule-driven radars
};

struct SensingParams {
  bool line_of_sight = false;       // ray-cast radar against blocks_sight islands
  double fighter_radar_cone = kPi;  // rad half-angle; pi = full circle (MaCA cone if smaller)
  double position_noise = 0.0;      // u, std-dev of detected position (future work, off)
  double bearing_noise = 0.0;       // rad, std-dev of passive bearings (future work, off)
  int comm_delay_steps = 0;         // team picture shared k steps late (future work, off)
};

struct CaptureParams {
  int capture_steps = 200;          // held steps from 0 to full capture
  int decay_steps = 400;            // steps for progress to decay from full to 0 when nobody holds
};

// Reward profiles (docs/training.md): `table1` = paper Table 1 exactly; `default` =
// Table 1 + the capture bonus; `mission` (the default) = `default` + a terminal
// win/loss reward for every unit of the side, survival paid only to a side that
// did not lose, and potential-based shaping toward the objective (Ng, Harada &
// Russell 1999). The mission-only fields (win, loss, approach, hold) are 0 in the
// other profiles unless a file sets them.
enum class RewardProfile : uint8_t { Default, Table1, Mission };
inline constexpr const char* kRewardProfileNames[] = {"default", "table1", "mission"};
enum class RewardAllocation : uint8_t { Individual, Team, Dynamic };
inline constexpr const char* kRewardAllocationNames[] = {"individual", "team", "dynamic"};

struct RewardParams {
  RewardProfile profile = RewardProfile::Mission;
  RewardAllocation allocation = RewardAllocation::Individual;
  double kill = 1.0;                // paper Table 1
  double failed_attack = -1.0;      // paper Table 1
  double detect = 1.0;              // paper Table 1
  double destroyed = -14.0;         // paper Table 1
  double survive = 14.0;            // paper Table 1 (at episode end); `mission`: only if the side did not lose
  double capture = 14.0;            // ours, per alive unit of the capturer; 0 in `table1`
  double assist = 0.5;              // dynamic mode: credit to detectors of a kill's target
  double win = 20.0;                // `mission`: every unit of the winning side, at episode end
  double loss = -20.0;              // `mission`: every unit of the losing side, at episode end
  double approach = 10.0;           // `mission`: potential weight of closeness to the objective
  double hold = 10.0;               // `mission`: potential weight of the own side's capture progress
  double shaping_gamma = 0.99;      // gamma of the shaping term gamma*Phi(s') - Phi(s); = train gamma
};

enum class Formation : uint8_t { Wedge, Line, Circle };
inline constexpr const char* kFormationNames[] = {"wedge", "line", "circle"};

struct TeamParams {
  int size = 7;                     // UAVs on this side (paper: 5..10; we go to 50+)
  int recon = 2;                    // recon UAVs; the rest are fighters (paper: 2)
  Formation formation = Formation::Wedge;
  std::optional<Vec2> spawn_center; // default: left (red) / right (blue) eighth of the map
  double spawn_radius = 50.0;       // jitter radius (paper Table 3 Random_limit)
  double spacing = 20.0;            // u between formation slots
  double spawn_clearance = 0.0;     // u the spawn area keeps from solid islands (validate)
  std::string policy = "rule";      // default policy for `simulate`
};

struct Scenario {
  std::string name = "untitled";
  std::string description;
  Vec2 map_size{800.0, 500.0};      // paper Table 3
  int max_steps = 13000;            // paper Table 2 (truncation)
  std::vector<Island> islands;
  TeamParams red;
  TeamParams blue;
  UavTypeParams fighter;            // radar 70 (paper Table 4)
  UavTypeParams recon{6.0, 2.0, 100.0, 0.26, 100.0};  // radar 100
  FlightParams flight;
  CombatParams combat;
  EwParams ew;
  SensingParams sensing;
  CaptureParams capture;
  RewardParams rewards;

  const TeamParams& team(int t) const { return t == 0 ? red : blue; }
  TeamParams& team(int t) { return t == 0 ? red : blue; }
  const UavTypeParams& uav(UavType t) const { return t == UavType::Fighter ? fighter : recon; }
  // Spawn centre after defaults: red on the left, blue mirrored on the right (paper 4.3).
  Vec2 spawn_center(int t) const;
  int objective_index() const;      // first objective island, -1 if none
};

// One validation problem, addressed by JSON path ("islands[1].vertices[3]").
struct Problem {
  std::string path;
  std::string message;
};

struct ScenarioLoad {
  std::optional<Scenario> scenario;  // set only when problems is empty
  std::vector<Problem> problems;
  // Whatever could be read (wrong fields keep their defaults), set whenever the
  // text was a JSON object: the editor opens it and lists `problems`.
  std::optional<Scenario> draft;
};

// Parse + validate. `source` names the file in messages. Never throws.
ScenarioLoad parse_scenario(const std::string& json_text, const std::string& source = "<string>");
ScenarioLoad load_scenario_file(const std::string& path);
// Semantic checks on an in-memory scenario (also used by the editor live).
std::vector<Problem> validate_scenario(const Scenario& s);
// Canonical JSON: every field, fixed key order, stable number format.
// load -> save -> load is identity.
std::string scenario_to_json(const Scenario& s);
// Atomic save (temp file + rename). Returns false and sets *error on failure.
bool save_scenario_file(const Scenario& s, const std::string& path, std::string* error);

// n v n on the default 800 x 500 map with one 160 x 100 objective island of
// `shape` at the centre, every other field at its default — the smallest
// battle of the paper's kind, for benchmarks, built-in fallbacks and tests.
Scenario one_island_scenario(const std::string& name, int per_side, IslandShape shape = IslandShape::Rectangle);

// Formats a problem as "FILE: PATH: MESSAGE".
std::string format_problem(const std::string& source, const Problem& p);

}  // namespace skyisle::sim
