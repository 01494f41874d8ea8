// sim/scenario/scenario_fields.cpp — the rows of the scenario field table (see
// scenario_fields.h). Ranges are what the simulator, the renderer and the
// editor can honour, not physics: Box2D clamps a body's move to 2 m = 20 u per
// step (sim/world/box2d_scale.h), the arena reserves missiles and units once at
// reset, per-unit counters are 16-bit in replays, and the editor draws a grid
// line every 100 u.
#include "sim/scenario/scenario_fields.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <sstream>
#include <type_traits>

namespace skyisle::sim {

namespace {

// Largest map side (u) and the coordinate/distance bounds derived from it.
constexpr double kMaxMapSide = 20000.0;
constexpr double kMinMapSide = 50.0;
constexpr double kMaxDistance = 30000.0;  // > the diagonal of the largest map
constexpr double kMaxReward = 1e6;

constexpr FieldRange closed(double lo, double hi) { return {lo, hi, false, false}; }
constexpr FieldRange open_lo(double lo, double hi) { return {lo, hi, true, false}; }
constexpr FieldRange none() { return {0.0, 0.0, false, true}; }

template <class S>
Field<S> angle(Field<S> f) {
  f.degrees = true;
  f.unit = "deg";
  return f;
}
template <class S>
Field<S> unit(Field<S> f, const char* u) {
  f.unit = u;
  return f;
}
template <class S>
Field<S> applies(Field<S> f, Applies a) {
  f.applies = a;
  return f;
}

}  // namespace

const std::vector<Field<Scenario>>& document_fields() {
  static const std::vector<Field<Scenario>> f = {
      {"name", &Scenario::name, none(), "Name shown by `validate`, the editor and replays."},
      {"description", &Scenario::description, none(), "Free text."},
      unit<Scenario>({"max_steps", &Scenario::max_steps, closed(1, 1000000),
                      "Episode length before truncation (paper Table 2)."},
                     "steps"),
  };
  return f;
}

const std::vector<Field<Scenario>>& map_fields() {
  // map_size is one Vec2 in the struct and two keys in JSON.
  static const std::vector<Field<Scenario>> f = {
      unit<Scenario>({"width", Vec2Component<Scenario>{&Scenario::map_size, 0}, closed(kMinMapSide, kMaxMapSide),
                      "Map width (paper Table 3: 800)."},
                     "u"),
      unit<Scenario>({"height", Vec2Component<Scenario>{&Scenario::map_size, 1}, closed(kMinMapSide, kMaxMapSide),
                      "Map height (paper Table 3: 500)."},
                     "u"),
  };
  return f;
}

const std::vector<Field<Island>>& island_fields() {
  static const std::vector<Field<Island>> f = [] {
    std::vector<Field<Island>> v = {
        {"name", &Island::name, none(), "Optional label, drawn by the editor at the island's centroid."},
        {"shape", enum_member<&Island::shape>(kIslandShapeNames), none(),
         "`ellipse`, `rectangle` and `triangle` are primitives placed by `center`, `size` and `rotation_deg`; "
         "`polygon` is given by `vertices` alone."},
        unit(applies<Island>({"center", &Island::center, closed(0, kMaxMapSide),
                              "Primitive only: [x, y] of the primitive's centre in map coordinates."},
                             Applies::Primitive),
             "u"),
        unit(applies<Island>({"size", &Island::size, open_lo(0, kMaxMapSide),
                              "Primitive only: [w, h] before rotation (ellipse: the axes; triangle: base and "
                              "height, apex along +y)."},
                             Applies::Primitive),
             "u"),
        angle(applies<Island>({"rotation_deg", &Island::rotation, closed(-360, 360),
                               "Primitive only: counter-clockwise rotation about `center`."},
                              Applies::Primitive)),
        {"quasi", &Island::quasi, closed(0, 0.3),
         "Radial jitter of every outline vertex by a factor in [1 - quasi, 1 + quasi] (paper 4.3 quasi shapes); "
         "0 = exact shape."},
        {"quasi_seed", &Island::quasi_seed, none(), "Seeds the jitter so the outline is reproducible (0..2^64-1)."},
        unit(applies<Island>({"vertices", &Island::vertices, closed(0, kMaxMapSide),
                              "Polygon only: [[x, y], ...], absolute map coordinates, counter-clockwise, simple "
                              "(no self-intersection), 3..256 points at least 0.5 u apart; concave outlines are "
                              "split into convex pieces."},
                             Applies::Polygon),
             "u"),
        {"objective", &Island::objective, none(),
         "The capture zone (at most one). When no island of a hand-written file says `objective`, the island "
         "nearest the map centre is it."},
        {"solid", &Island::solid, none(), "Terrain: a UAV that enters it crashes. An objective cannot be solid."},
        {"blocks_sight", &Island::blocks_sight, none(),
         "Cuts radar line of sight when `sensing.line_of_sight` is on; needs `solid`."},
    };
    v[3].axes[0] = "w";
    v[3].axes[1] = "h";
    return v;
  }();
  return f;
}

const std::vector<Field<TeamParams>>& team_fields() {
  static const std::vector<Field<TeamParams>> f = {
      {"size", &TeamParams::size, closed(1, 200), "UAVs on this side (paper: 5..10)."},
      {"recon", &TeamParams::recon, closed(1, 200),
       "Recon UAVs (the rest are fighters); 1..size (paper: 2)."},
      {"formation", enum_member<&TeamParams::formation>(kFormationNames), none(),
       "Initial formation: `wedge`, `line` or `circle` (sim/scenario/spawn.h)."},
      unit<TeamParams>({"spawn_center", &TeamParams::spawn_center, closed(0, kMaxMapSide),
                        "[x, y] of the formation centre, or null = the left (red) / right (blue) eighth of the "
                        "map at half height. The spawn area must not touch a solid island."},
                       "u"),
      unit<TeamParams>({"spawn_radius", &TeamParams::spawn_radius, closed(0, 1000),
                        "Each UAV is jittered uniformly in a disc of this radius (paper Table 3 Random_limit)."},
                       "u"),
      unit<TeamParams>({"spacing", &TeamParams::spacing, open_lo(0, 1000), "Distance between formation slots."},
                       "u"),
      unit<TeamParams>({"spawn_clearance", &TeamParams::spawn_clearance, closed(0, 1000),
                        "Extra gap the spawn area must keep from every solid island (checked by validate)."},
                       "u"),
      {"policy", &TeamParams::policy, none(), "Default policy for `simulate` (`rule`, `rule-capture`, `idle`, `random`, or a checkpoint)."},
  };
  return f;
}

const std::vector<Field<UavTypeParams>>& uav_fields() {
  static const std::vector<Field<UavTypeParams>> f = {
      unit<UavTypeParams>({"max_speed", &UavTypeParams::max_speed, open_lo(0, 20),
                           "Top speed (paper Table 3); at most 20 u/step, Box2D's per-step move limit."},
                          "u/step"),
      unit<UavTypeParams>({"min_speed", &UavTypeParams::min_speed, open_lo(0, 20),
                           "Stall floor of a fixed-wing UAV; <= max_speed."},
                          "u/step"),
      {"hit_points", &UavTypeParams::hit_points, open_lo(0, 1e6), "Paper Table 3."},
      angle<UavTypeParams>({"max_turn_deg", &UavTypeParams::max_turn, open_lo(0, 180),
                            "Heading change per step at full bank (paper Table 3)."}),
      unit<UavTypeParams>({"radar_range", &UavTypeParams::radar_range, open_lo(0, kMaxDistance),
                           "Radar detection range (paper Table 4: fighter 70, recon 100)."},
                          "u"),
  };
  return f;
}

const std::vector<Field<FlightParams>>& flight_fields() {
  static const std::vector<Field<FlightParams>> f = {
      angle<FlightParams>({"max_roll_deg", &FlightParams::max_roll, open_lo(0, 89),
                           "Bank limit (paper 3.2: -30 < roll < 30); below 90 so tan(roll) stays finite."}),
      angle<FlightParams>({"max_roll_rate_deg", &FlightParams::max_roll_rate, open_lo(0, 180),
                           "Roll change per step at roll-rate command 1."}),
      unit<FlightParams>({"max_accel", &FlightParams::max_accel, open_lo(0, 20),
                          "Speed change per step at thrust command 1."},
                         "u/step^2"),
  };
  return f;
}

const std::vector<Field<CombatParams>>& combat_fields() {
  static const std::vector<Field<CombatParams>> f = {
      {"damage", &CombatParams::damage, open_lo(0, 1e6), "Hit points removed by one hit (paper Table 4)."},
      unit<CombatParams>({"weapon_range", &CombatParams::weapon_range, open_lo(0, kMaxDistance),
                          "Missile range (paper Table 4)."},
                         "u"),
      angle<CombatParams>({"attack_cone_deg", &CombatParams::attack_cone, open_lo(0, 180),
                           "Half-angle of the attack cone about the heading; 180 = all around (paper Table 4)."}),
      {"hit_probability", &CombatParams::hit_probability, closed(0, 1),
       "Chance that a missile in range hits (paper Table 4 attack percent)."},
      {"aim_bias", &CombatParams::aim_bias, closed(1, 100),
       "Range falloff of the hit chance: p = hit_probability * exp(-(aim_bias - 1) * d / weapon_range); 1 = none "
       "(paper Table 3 attack deviation)."},
      {"missiles", &CombatParams::missiles, closed(0, 1000), "Missiles per fighter."},
      unit<CombatParams>({"cooldown_steps", &CombatParams::cooldown_steps, closed(0, 10000),
                          "Steps between two shots of one fighter."},
                         "steps"),
      unit<CombatParams>({"missile_delay_steps", &CombatParams::missile_delay_steps, closed(0, 10000),
                          "Steps from launch to resolution (MaCA: 4-10); 0 = instant."},
                         "steps"),
      {"uav_collisions", &CombatParams::uav_collisions, none(), "UAV-UAV collisions destroy both."},
  };
  return f;
}

const std::vector<Field<EwParams>>& ew_fields() {
  static const std::vector<Field<EwParams>> f = {
      {"enabled", &EwParams::enabled, none(), "Electronic warfare on or off."},
      {"frequencies", &EwParams::frequencies, closed(1, 64), "Radar frequency points K."},
      unit<EwParams>({"jam_range", &EwParams::jam_range, closed(0, kMaxDistance), "Jammer range."}, "u"),
      angle<EwParams>({"jam_sector_deg", &EwParams::jam_sector, open_lo(0, 180), "Half-angle of the jam sector."}),
      {"spot_factor", &EwParams::spot_factor, closed(0, 1),
       "Radar range multiplier when spot-jammed on its own frequency; <= barrage_factor."},
      {"barrage_factor", &EwParams::barrage_factor, closed(0, 1), "Radar range multiplier under barrage jamming."},
      unit<EwParams>({"passive_range", &EwParams::passive_range, closed(0, kMaxDistance),
                      "Jammer receivers sense bearing and frequency of radars within this range."},
                     "u"),
      unit<EwParams>({"hop_period", &EwParams::hop_period, closed(1, 100000),
                      "Steps between frequency hops of rule-driven radars."},
                     "steps"),
  };
  return f;
}

const std::vector<Field<SensingParams>>& sensing_fields() {
  static const std::vector<Field<SensingParams>> f = {
      {"line_of_sight", &SensingParams::line_of_sight, none(), "Ray-cast radar against `blocks_sight` islands."},
      angle<SensingParams>({"fighter_radar_cone_deg", &SensingParams::fighter_radar_cone, open_lo(0, 180),
                            "Half-angle of a fighter's radar; 180 = full circle."}),
      unit<SensingParams>({"position_noise", &SensingParams::position_noise, closed(0, 1000),
                           "Standard deviation of a detected position (0 = off)."},
                          "u"),
      angle<SensingParams>({"bearing_noise_deg", &SensingParams::bearing_noise, closed(0, 180),
                            "Standard deviation of passive bearings (0 = off)."}),
      unit<SensingParams>({"comm_delay_steps", &SensingParams::comm_delay_steps, closed(0, 1000),
                           "The team picture is shared this many steps late (0 = off)."},
                          "steps"),
  };
  return f;
}

const std::vector<Field<CaptureParams>>& capture_fields() {
  static const std::vector<Field<CaptureParams>> f = {
      unit<CaptureParams>({"capture_steps", &CaptureParams::capture_steps, closed(1, 1000000),
                           "Held steps from 0 to full capture."},
                          "steps"),
      unit<CaptureParams>({"decay_steps", &CaptureParams::decay_steps, closed(1, 1000000),
                           "Steps for progress to decay from full to 0 when nobody holds the island."},
                          "steps"),
  };
  return f;
}

const std::vector<Field<RewardParams>>& reward_fields() {
  static const std::vector<Field<RewardParams>> f = {
      {"profile", enum_member<&RewardParams::profile>(kRewardProfileNames), none(),
       "`table1` = paper Table 1 exactly (capture 0); `default` = Table 1 + capture bonus; `mission` = `default` "
       "+ win/loss and shaping toward the objective (docs/training.md). Fields a profile does not use are 0 "
       "unless the file sets them."},
      {"allocation", enum_member<&RewardParams::allocation>(kRewardAllocationNames), none(),
       "`individual`, `team` or `dynamic` credit assignment."},
      {"kill", &RewardParams::kill, closed(-kMaxReward, kMaxReward), "Paper Table 1."},
      {"failed_attack", &RewardParams::failed_attack, closed(-kMaxReward, kMaxReward), "Paper Table 1."},
      {"detect", &RewardParams::detect, closed(-kMaxReward, kMaxReward), "Paper Table 1."},
      {"destroyed", &RewardParams::destroyed, closed(-kMaxReward, kMaxReward), "Paper Table 1."},
      {"survive", &RewardParams::survive, closed(-kMaxReward, kMaxReward),
       "Paper Table 1, at episode end; `mission`: only to a side that did not lose."},
      {"capture", &RewardParams::capture, closed(-kMaxReward, kMaxReward),
       "Per alive unit of the side that captures the objective; 0 in `table1`."},
      {"assist", &RewardParams::assist, closed(-kMaxReward, kMaxReward),
       "`dynamic` allocation: credit to the detectors of a kill's target."},
      {"win", &RewardParams::win, closed(-kMaxReward, kMaxReward),
       "`mission`: every unit of the winning side, at episode end."},
      {"loss", &RewardParams::loss, closed(-kMaxReward, kMaxReward),
       "`mission`: every unit of the losing side, at episode end."},
      {"approach", &RewardParams::approach, closed(-kMaxReward, kMaxReward),
       "`mission`: potential weight of closeness to the objective."},
      {"hold", &RewardParams::hold, closed(-kMaxReward, kMaxReward),
       "`mission`: potential weight of the own side's capture progress."},
      {"shaping_gamma", &RewardParams::shaping_gamma, closed(0, 1),
       "Gamma of the shaping term gamma * Phi(s') - Phi(s); use the training gamma."},
  };
  return f;
}

const std::vector<const char*>& document_keys() {
  static const std::vector<const char*> k = {"format", "version", "name",   "description", "map",
                                             "max_steps", "islands", "teams", "uav",        "flight",
                                             "combat", "ew",      "sensing", "capture",    "rewards"};
  return k;
}

std::string format_range(const FieldRange& r, bool integer) {
  if (r.none) return "";
  char buf[96];
  if (integer) {
    std::snprintf(buf, sizeof buf, "%.0f..%.0f", r.lo, r.hi);
  } else {
    std::snprintf(buf, sizeof buf, "%c%.10g, %.10g]", r.lo_open ? '(' : '[', r.lo, r.hi);
  }
  return buf;
}

namespace {

template <class S>
std::string type_name(const Field<S>& f) {
  return std::visit(
      [&](auto m) -> std::string {
        using M = decltype(m);
        if constexpr (std::is_same_v<M, double S::*>) {
          return f.degrees ? "angle (degrees)" : "number";
        } else if constexpr (std::is_same_v<M, int S::*>) {
          return "integer";
        } else if constexpr (std::is_same_v<M, uint64_t S::*>) {
          return "integer >= 0 (64-bit)";
        } else if constexpr (std::is_same_v<M, bool S::*>) {
          return "true / false";
        } else if constexpr (std::is_same_v<M, std::string S::*>) {
          return "string";
        } else if constexpr (std::is_same_v<M, Vec2 S::*>) {
          return std::string("[") + f.axes[0] + ", " + f.axes[1] + "]";
        } else if constexpr (std::is_same_v<M, Vec2Component<S>>) {
          return "number";
        } else if constexpr (std::is_same_v<M, std::optional<Vec2> S::*>) {
          return "[x, y] or null";
        } else if constexpr (std::is_same_v<M, std::vector<Vec2> S::*>) {
          return "[[x, y], ...]";
        } else {
          std::string t = "one of";
          for (size_t i = 0; i < m.names.size(); ++i) t += std::string(i ? ", " : " ") + "`" + m.names[i] + "`";
          return t;
        }
      },
      f.member);
}

template <class S>
bool is_integer(const Field<S>& f) {
  return std::holds_alternative<int S::*>(f.member);
}

std::string cell(std::string text) {
  std::string out;
  for (char c : text) out += c == '|' ? std::string("\\|") : std::string(1, c);
  return out;
}

template <class S>
void table(std::ostringstream& o, const std::vector<Field<S>>& fields, const nlohmann::ordered_json& defaults) {
  o << "| field | type | default | range | unit | description |\n";
  o << "|---|---|---|---|---|---|\n";
  for (const Field<S>& f : fields) {
    const auto it = defaults.find(f.key);
    const std::string def = it == defaults.end() ? "(none)" : it->dump();
    o << "| `" << f.key << "` | " << cell(type_name(f)) << " | `" << cell(def) << "` | "
      << cell(format_range(f.range, is_integer(f))) << " | " << f.unit << " | " << cell(f.doc) << " |\n";
  }
  o << "\n";
}

}  // namespace

std::string scenario_reference_markdown() {
  using Json = nlohmann::ordered_json;
  Scenario with_island;
  with_island.islands.push_back(Island{});
  const Json defaults = Json::parse(scenario_to_json(with_island));
  std::ostringstream o;
  o << "# Scenario file reference\n\n"
       "<!-- Generated by `skyisle validate --reference` from the field table in sim/scenario/scenario_fields.cpp;\n"
       "     a test keeps this page in sync. Do not edit by hand. -->\n\n"
       "A scenario is one JSON object. It starts with `\"format\": \"skyisle.scenario\"` and `\"version\": 1`;\n"
       "every other field is optional and takes the default below. `skyisle validate FILE` checks a file and\n"
       "reports every problem as `FILE: PATH: MESSAGE`; `skyisle edit` / `skyisle gui` open a file with problems\n"
       "and list them in the Problems panel. Saving writes every field in the order of this page.\n\n"
       "Units: map units `u` (the map is `map.width` x `map.height`, origin at the lower-left corner, y up),\n"
       "simulation steps, and degrees for every `*_deg` field (radians inside the simulator). Ranges are\n"
       "closed `[lo, hi]` unless written `(lo, hi]`; integer ranges are written `lo..hi`. The ranges are\n"
       "what the simulator, the renderer and the editor can honour (e.g. at most 20 u/step: Box2D's per-step\n"
       "move limit at 10 u per metre).\n\n"
       "Rules between fields: `recon` <= `size`; `min_speed` <= `max_speed`; `ew.spot_factor` <=\n"
       "`ew.barrage_factor`; at most one objective island, which is not solid; `blocks_sight` needs `solid`;\n"
       "every island lies inside the map; a team's spawn area (formation extent + `spawn_radius` around the\n"
       "spawn centre) must not touch a solid island.\n\n";
  o << "## Document\n\n";
  table(o, document_fields(), defaults);
  for_each_section([&](const auto& sec) {
    const std::string path = sec.path;
    if (path.empty()) return;
    Json at = defaults;
    size_t pos = 0;
    while (true) {
      const size_t dot = path.find('.', pos);
      at = Json(at[path.substr(pos, dot == std::string::npos ? std::string::npos : dot - pos)]);
      if (dot == std::string::npos) break;
      pos = dot + 1;
    }
    o << "## `" << path << "`\n\n" << sec.doc << "\n\n";
    table(o, *sec.fields, at);
    if (path == "map") {
      o << "## `islands`\n\n"
           "An array of island objects, drawn and simulated in order. Primitive shapes (`ellipse`, `rectangle`,\n"
           "`triangle`) are placed by `center`, `size` and `rotation_deg`; a `polygon` is given only by its\n"
           "`vertices` (absolute map coordinates, counter-clockwise, simple) and refuses `center`, `size` and\n"
           "`rotation_deg`. A primitive's `vertices` must be empty. `quasi` > 0 jitters the outline\n"
           "reproducibly from `quasi_seed`. The defaults below are those of an island written without them\n"
           "(an ellipse).\n\n";
      table(o, island_fields(), defaults["islands"][0]);
    }
  });
  return o.str();
}

}  // namespace skyisle::sim
