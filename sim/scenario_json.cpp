// sim/scenario_json.cpp — scenario files (SPEC 3): parse with every problem
// reported by JSON path, then validate; canonical save (every field, fixed key
// order, shortest round-trip numbers) written atomically.
// Angles are degrees in JSON (`*_deg`) and radians in the struct (SPEC 2).
#include <nlohmann/json.hpp>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>
#include <utility>

#include "sim/scenario.h"

namespace skyisle::sim {

namespace {

using Json = nlohmann::ordered_json;  // ordered: canonical key order on save, file order in messages

constexpr const char* kFormat = "skyisle.scenario";
constexpr int kVersion = 1;
constexpr std::uintmax_t kMaxFileBytes = 64u << 20;  // a scenario is kilobytes; refuse to slurp a disk image

template <class E>
using Names = std::initializer_list<std::pair<const char*, E>>;

const Names<IslandShape> kShapeNames = {{"ellipse", IslandShape::Ellipse},
                                        {"rectangle", IslandShape::Rectangle},
                                        {"triangle", IslandShape::Triangle},
                                        {"polygon", IslandShape::Polygon}};
const Names<Formation> kFormationNames = {
    {"wedge", Formation::Wedge}, {"line", Formation::Line}, {"circle", Formation::Circle}};
const Names<RewardProfile> kProfileNames = {
    {"default", RewardProfile::Default}, {"table1", RewardProfile::Table1}, {"mission", RewardProfile::Mission}};
const Names<RewardAllocation> kAllocationNames = {{"individual", RewardAllocation::Individual},
                                                  {"team", RewardAllocation::Team},
                                                  {"dynamic", RewardAllocation::Dynamic}};

template <class E>
const char* name_of(const Names<E>& names, E v) {
  for (const auto& [n, e] : names)
    if (e == v) return n;
  return "?";
}

size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (size_t j = 1; j <= b.size(); ++j)
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1)});
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

std::string join_path(const std::string& base, const std::string& key) {
  return base.empty() ? key : base + "." + key;
}

std::string fmt_num(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

// Reads typed fields out of JSON objects, recording a Problem (never throwing)
// for every wrong type, so one pass reports everything that is wrong.
class Reader {
 public:
  explicit Reader(std::vector<Problem>& out) : out_(out) {}

  void add(const std::string& path, const std::string& msg) { out_.push_back({path, msg}); }

  void type_error(const std::string& path, const char* expected, const Json& got) {
    add(path, std::string("expected ") + expected + ", got " + got.type_name());
  }

  // True when `j` is an object; reports unknown keys with the nearest known one.
  bool object(const Json& j, const std::string& path, std::initializer_list<const char*> keys) {
    if (!j.is_object()) {
      type_error(path.empty() ? "(document)" : path, "an object", j);
      return false;
    }
    for (const auto& [k, v] : j.items()) {
      bool known = std::any_of(keys.begin(), keys.end(), [&](const char* key) { return k == key; });
      if (known) continue;
      std::string best;
      size_t best_d = std::numeric_limits<size_t>::max();
      for (const char* key : keys) {
        size_t d = edit_distance(k, key);
        if (d < best_d) best_d = d, best = key;
      }
      const size_t limit = std::max<size_t>(2, k.size() / 3);
      std::string msg = "unknown field";
      if (best_d <= limit) {
        msg += "; did you mean " + best + "?";
      } else {
        msg += " (known fields:";
        for (const char* key : keys) msg += std::string(" ") + key;
        msg += ")";
      }
      add(join_path(path, k), msg);
    }
    return true;
  }

  static const Json* find(const Json& obj, const char* key) {
    auto it = obj.find(key);
    return it == obj.end() ? nullptr : &*it;
  }

  bool number_value(const Json& v, const std::string& path, double& out) {
    if (!v.is_number()) {
      type_error(path, "a number", v);
      return false;
    }
    double d = v.get<double>();
    if (!std::isfinite(d)) {
      add(path, "number out of range");
      return false;
    }
    out = d;
    return true;
  }

  void number(const Json& obj, const std::string& base, const char* key, double& out) {
    if (const Json* v = find(obj, key)) number_value(*v, join_path(base, key), out);
  }

  void degrees(const Json& obj, const std::string& base, const char* key, double& out_rad) {
    double d = 0.0;
    if (const Json* v = find(obj, key); v && number_value(*v, join_path(base, key), d)) out_rad = deg_to_rad(d);
  }

  void integer(const Json& obj, const std::string& base, const char* key, int& out) {
    const Json* v = find(obj, key);
    if (!v) return;
    const std::string path = join_path(base, key);
    if (v->is_number_integer()) {
      // is_number_integer covers both signed and unsigned storage.
      if (v->is_number_unsigned() ? v->get<uint64_t>() > uint64_t(std::numeric_limits<int>::max())
                                  : (v->get<int64_t>() > std::numeric_limits<int>::max() ||
                                     v->get<int64_t>() < std::numeric_limits<int>::min())) {
        add(path, "integer out of range");
        return;
      }
      out = int(v->get<int64_t>());
    } else if (v->is_number_float()) {
      add(path, "expected an integer, got " + fmt_num(v->get<double>()));
    } else {
      type_error(path, "an integer", *v);
    }
  }

  void unsigned64(const Json& obj, const std::string& base, const char* key, uint64_t& out) {
    const Json* v = find(obj, key);
    if (!v) return;
    const std::string path = join_path(base, key);
    if (v->is_number_unsigned()) {
      out = v->get<uint64_t>();
    } else if (v->is_number_integer()) {
      add(path, "expected a non-negative integer, got " + std::to_string(v->get<int64_t>()));
    } else {
      type_error(path, "a non-negative integer", *v);
    }
  }

  void boolean(const Json& obj, const std::string& base, const char* key, bool& out) {
    const Json* v = find(obj, key);
    if (!v) return;
    if (v->is_boolean()) {
      out = v->get<bool>();
    } else {
      type_error(join_path(base, key), "true or false", *v);
    }
  }

  void string(const Json& obj, const std::string& base, const char* key, std::string& out) {
    const Json* v = find(obj, key);
    if (!v) return;
    if (v->is_string()) {
      out = v->get<std::string>();
    } else {
      type_error(join_path(base, key), "a string", *v);
    }
  }

  template <class E>
  void enumeration(const Json& obj, const std::string& base, const char* key, E& out, const Names<E>& names) {
    const Json* v = find(obj, key);
    if (!v) return;
    const std::string path = join_path(base, key);
    if (!v->is_string()) {
      type_error(path, "a string", *v);
      return;
    }
    const std::string s = v->get<std::string>();
    std::string choices;
    for (const auto& [n, e] : names) {
      if (s == n) {
        out = e;
        return;
      }
      choices += choices.empty() ? "" : ", ";
      choices += std::string("\"") + n + "\"";
    }
    add(path, "unknown value \"" + s + "\"; expected one of " + choices);
  }

  bool vec2_value(const Json& v, const std::string& path, Vec2& out) {
    if (!v.is_array() || v.size() != 2) {
      if (v.is_array())
        add(path, "expected [x, y], got an array of " + std::to_string(v.size()));
      else
        type_error(path, "[x, y]", v);
      return false;
    }
    Vec2 r;
    bool ok = number_value(v[0], path + "[0]", r.x);
    ok = number_value(v[1], path + "[1]", r.y) && ok;
    if (ok) out = r;
    return ok;
  }

  void vec2(const Json& obj, const std::string& base, const char* key, Vec2& out) {
    if (const Json* v = find(obj, key)) vec2_value(*v, join_path(base, key), out);
  }

  // Returns the sub-object when present and an object (unknown keys reported).
  const Json* section(const Json& obj, const std::string& base, const char* key,
                      std::initializer_list<const char*> keys) {
    const Json* v = find(obj, key);
    if (!v) return nullptr;
    return object(*v, join_path(base, key), keys) ? v : nullptr;
  }

 private:
  std::vector<Problem>& out_;
};

void read_island(Reader& r, const Json& j, const std::string& path, Island& is) {
  if (!r.object(j, path, {"name", "shape", "center", "size", "rotation_deg", "quasi", "quasi_seed", "vertices",
                          "objective", "solid", "blocks_sight"}))
    return;
  r.string(j, path, "name", is.name);
  r.enumeration(j, path, "shape", is.shape, kShapeNames);
  r.vec2(j, path, "center", is.center);
  r.vec2(j, path, "size", is.size);
  r.degrees(j, path, "rotation_deg", is.rotation);
  r.number(j, path, "quasi", is.quasi);
  r.unsigned64(j, path, "quasi_seed", is.quasi_seed);
  if (const Json* v = Reader::find(j, "vertices")) {
    const std::string vp = path + ".vertices";
    if (!v->is_array()) {
      r.type_error(vp, "an array of [x, y]", *v);
    } else {
      is.vertices.clear();
      is.vertices.reserve(v->size());
      for (size_t k = 0; k < v->size(); ++k) {
        Vec2 p;
        if (r.vec2_value((*v)[k], vp + "[" + std::to_string(k) + "]", p)) is.vertices.push_back(p);
      }
    }
  }
  r.boolean(j, path, "objective", is.objective);
  r.boolean(j, path, "solid", is.solid);
  r.boolean(j, path, "blocks_sight", is.blocks_sight);
}

void read_team(Reader& r, const Json& teams, const char* key, TeamParams& tp) {
  const Json* j = r.section(teams, "teams", key,
                            {"size", "recon", "formation", "spawn_center", "spawn_radius", "spacing", "policy"});
  if (!j) return;
  const std::string path = std::string("teams.") + key;
  r.integer(*j, path, "size", tp.size);
  r.integer(*j, path, "recon", tp.recon);
  r.enumeration(*j, path, "formation", tp.formation, kFormationNames);
  if (const Json* v = Reader::find(*j, "spawn_center")) {
    Vec2 c;
    if (v->is_null())
      tp.spawn_center.reset();  // null = the default left/right eighth of the map
    else if (r.vec2_value(*v, path + ".spawn_center", c))
      tp.spawn_center = c;
  }
  r.number(*j, path, "spawn_radius", tp.spawn_radius);
  r.number(*j, path, "spacing", tp.spacing);
  r.string(*j, path, "policy", tp.policy);
}

void read_uav(Reader& r, const Json& uav, const char* key, UavTypeParams& u) {
  const Json* j = r.section(uav, "uav", key, {"max_speed", "min_speed", "hit_points", "max_turn_deg", "radar_range"});
  if (!j) return;
  const std::string path = std::string("uav.") + key;
  r.number(*j, path, "max_speed", u.max_speed);
  r.number(*j, path, "min_speed", u.min_speed);
  r.number(*j, path, "hit_points", u.hit_points);
  r.degrees(*j, path, "max_turn_deg", u.max_turn);
  r.number(*j, path, "radar_range", u.radar_range);
}

void read_document(Reader& r, const Json& doc, Scenario& s) {
  if (!r.object(doc, "", {"format", "version", "name", "description", "map", "max_steps", "islands", "teams", "uav",
                          "flight", "combat", "ew", "sensing", "capture", "rewards"}))
    return;
  // Format and version first: a file of another kind should say so, not list
  // fifty unknown fields.
  if (const Json* f = Reader::find(doc, "format")) {
    if (!f->is_string())
      r.type_error("format", "a string", *f);
    else if (f->get<std::string>() != kFormat)
      r.add("format", "expected \"" + std::string(kFormat) + "\", got \"" + f->get<std::string>() + "\"");
  } else {
    r.add("format", "missing; a scenario file starts with \"format\": \"" + std::string(kFormat) + "\"");
  }
  if (const Json* v = Reader::find(doc, "version")) {
    if (!v->is_number_integer())
      r.type_error("version", "an integer", *v);
    else if (v->get<int64_t>() != kVersion)
      r.add("version", "unsupported version " + std::to_string(v->get<int64_t>()) + " (this build reads version " +
                           std::to_string(kVersion) + ")");
  } else {
    r.add("version", "missing; expected \"version\": " + std::to_string(kVersion));
  }

  r.string(doc, "", "name", s.name);
  r.string(doc, "", "description", s.description);
  if (const Json* m = r.section(doc, "", "map", {"width", "height"})) {
    r.number(*m, "map", "width", s.map_size.x);
    r.number(*m, "map", "height", s.map_size.y);
  }
  r.integer(doc, "", "max_steps", s.max_steps);

  bool any_objective_key = false;
  if (const Json* isl = Reader::find(doc, "islands")) {
    if (!isl->is_array()) {
      r.type_error("islands", "an array", *isl);
    } else {
      s.islands.assign(isl->size(), Island{});
      for (size_t i = 0; i < isl->size(); ++i) {
        const Json& ij = (*isl)[i];
        if (ij.is_object() && ij.contains("objective")) any_objective_key = true;
        read_island(r, ij, "islands[" + std::to_string(i) + "]", s.islands[i]);
      }
    }
  }
  // SPEC 2: the objective is "the central island by default". When the file
  // says nothing about objectives, the island nearest the map centre is it;
  // saving writes the flags explicitly, so this applies to hand-written files only.
  if (!any_objective_key && !s.islands.empty()) {
    const Vec2 mid = s.map_size * 0.5;
    size_t best = 0;
    double best_d = std::numeric_limits<double>::infinity();
    for (size_t i = 0; i < s.islands.size(); ++i) {
      const Island& is = s.islands[i];
      Vec2 c = is.center;
      if (is.shape == IslandShape::Polygon && !is.vertices.empty()) {
        c = {0.0, 0.0};
        for (Vec2 v : is.vertices) c = c + v;
        c = c * (1.0 / double(is.vertices.size()));
      }
      const double d = length(c - mid);
      if (d < best_d) best_d = d, best = i;
    }
    if (!s.islands[best].solid) s.islands[best].objective = true;
  }

  if (const Json* t = r.section(doc, "", "teams", {"red", "blue"})) {
    read_team(r, *t, "red", s.red);
    read_team(r, *t, "blue", s.blue);
  }
  if (const Json* u = r.section(doc, "", "uav", {"fighter", "recon"})) {
    read_uav(r, *u, "fighter", s.fighter);
    read_uav(r, *u, "recon", s.recon);
  }
  if (const Json* f = r.section(doc, "", "flight", {"max_roll_deg", "max_roll_rate_deg", "max_accel"})) {
    r.degrees(*f, "flight", "max_roll_deg", s.flight.max_roll);
    r.degrees(*f, "flight", "max_roll_rate_deg", s.flight.max_roll_rate);
    r.number(*f, "flight", "max_accel", s.flight.max_accel);
  }
  if (const Json* c = r.section(doc, "", "combat",
                                {"damage", "weapon_range", "attack_cone_deg", "hit_probability", "aim_bias",
                                 "missiles", "cooldown_steps", "missile_delay_steps", "uav_collisions"})) {
    CombatParams& cb = s.combat;
    r.number(*c, "combat", "damage", cb.damage);
    r.number(*c, "combat", "weapon_range", cb.weapon_range);
    r.degrees(*c, "combat", "attack_cone_deg", cb.attack_cone);
    r.number(*c, "combat", "hit_probability", cb.hit_probability);
    r.number(*c, "combat", "aim_bias", cb.aim_bias);
    r.integer(*c, "combat", "missiles", cb.missiles);
    r.integer(*c, "combat", "cooldown_steps", cb.cooldown_steps);
    r.integer(*c, "combat", "missile_delay_steps", cb.missile_delay_steps);
    r.boolean(*c, "combat", "uav_collisions", cb.uav_collisions);
  }
  if (const Json* e = r.section(doc, "", "ew",
                                {"enabled", "frequencies", "jam_range", "jam_sector_deg", "spot_factor",
                                 "barrage_factor", "passive_range", "hop_period"})) {
    EwParams& ew = s.ew;
    r.boolean(*e, "ew", "enabled", ew.enabled);
    r.integer(*e, "ew", "frequencies", ew.frequencies);
    r.number(*e, "ew", "jam_range", ew.jam_range);
    r.degrees(*e, "ew", "jam_sector_deg", ew.jam_sector);
    r.number(*e, "ew", "spot_factor", ew.spot_factor);
    r.number(*e, "ew", "barrage_factor", ew.barrage_factor);
    r.number(*e, "ew", "passive_range", ew.passive_range);
    r.integer(*e, "ew", "hop_period", ew.hop_period);
  }
  if (const Json* n = r.section(doc, "", "sensing",
                                {"line_of_sight", "fighter_radar_cone_deg", "position_noise", "bearing_noise_deg",
                                 "comm_delay_steps"})) {
    SensingParams& sn = s.sensing;
    r.boolean(*n, "sensing", "line_of_sight", sn.line_of_sight);
    r.degrees(*n, "sensing", "fighter_radar_cone_deg", sn.fighter_radar_cone);
    r.number(*n, "sensing", "position_noise", sn.position_noise);
    r.degrees(*n, "sensing", "bearing_noise_deg", sn.bearing_noise);
    r.integer(*n, "sensing", "comm_delay_steps", sn.comm_delay_steps);
  }
  if (const Json* c = r.section(doc, "", "capture", {"capture_steps", "decay_steps"})) {
    r.integer(*c, "capture", "capture_steps", s.capture.capture_steps);
    r.integer(*c, "capture", "decay_steps", s.capture.decay_steps);
  }
  if (const Json* w = r.section(doc, "", "rewards",
                                {"profile", "allocation", "kill", "failed_attack", "detect", "destroyed", "survive",
                                 "capture", "assist", "win", "loss", "approach", "hold", "shaping_gamma"})) {
    RewardParams& rw = s.rewards;
    r.enumeration(*w, "rewards", "profile", rw.profile, kProfileNames);
    r.enumeration(*w, "rewards", "allocation", rw.allocation, kAllocationNames);
    r.number(*w, "rewards", "kill", rw.kill);
    r.number(*w, "rewards", "failed_attack", rw.failed_attack);
    r.number(*w, "rewards", "detect", rw.detect);
    r.number(*w, "rewards", "destroyed", rw.destroyed);
    r.number(*w, "rewards", "survive", rw.survive);
    r.number(*w, "rewards", "assist", rw.assist);
    // Paper Table 1 has no capture reward: the `table1` profile zeroes it
    // unless the file sets it explicitly.
    if (rw.profile == RewardProfile::Table1) rw.capture = 0.0;
    r.number(*w, "rewards", "capture", rw.capture);
    // The outcome and shaping terms belong to `mission` (docs/training.md): the
    // other profiles zero them unless the file sets them explicitly.
    if (rw.profile != RewardProfile::Mission) rw.win = rw.loss = rw.approach = rw.hold = 0.0;
    r.number(*w, "rewards", "win", rw.win);
    r.number(*w, "rewards", "loss", rw.loss);
    r.number(*w, "rewards", "approach", rw.approach);
    r.number(*w, "rewards", "hold", rw.hold);
    r.number(*w, "rewards", "shaping_gamma", rw.shaping_gamma);
  }
}

// Line and column (1-based) of a byte offset, for JSON syntax errors.
std::pair<size_t, size_t> line_col(const std::string& text, size_t byte) {
  size_t line = 1, col = 1;
  const size_t end = std::min(byte, text.size());
  for (size_t i = 0; i < end; ++i) {
    if (text[i] == '\n') {
      ++line;
      col = 1;
    } else {
      ++col;
    }
  }
  return {line, col};
}

// nlohmann keeps the last of two equal keys silently; a scenario that sets a
// field twice is almost always an editing mistake, so the parser callback
// tracks the JSON path of every key and reports repeats.
class DuplicateKeyFinder {
 public:
  static constexpr int kMaxDepth = 32;
  struct TooDeep {};

  explicit DuplicateKeyFinder(std::vector<Problem>& out) : out_(out) {}

  bool operator()(int depth, nlohmann::json::parse_event_t event, Json& parsed) {
    using E = nlohmann::json::parse_event_t;
    // A scenario nests 5 levels; refusing absurd depth keeps the path strings
    // (and nlohmann's own recursion when destroying values) bounded.
    if (depth > kMaxDepth) throw TooDeep{};
    switch (event) {
      case E::object_start:
      case E::array_start:
        frames_.push_back({event == E::array_start, 0, element_path(), {}, {}});
        break;
      case E::key:
        if (!frames_.empty() && parsed.is_string()) {
          Frame& f = frames_.back();
          f.key = parsed.get<std::string>();
          if (!f.keys.insert(f.key).second)
            out_.push_back({join_path(f.path, f.key), "duplicate field (set twice in the same object)"});
        }
        break;
      case E::value:
        if (!frames_.empty() && frames_.back().array) ++frames_.back().index;
        break;
      case E::object_end:
      case E::array_end:
        if (!frames_.empty()) frames_.pop_back();
        if (!frames_.empty() && frames_.back().array) ++frames_.back().index;
        break;
    }
    return true;
  }

 private:
  struct Frame {
    bool array;
    size_t index;
    std::string path;
    std::string key;
    std::set<std::string> keys;
  };
  std::string element_path() const {
    if (frames_.empty()) return "";
    const Frame& f = frames_.back();
    return f.array ? f.path + "[" + std::to_string(f.index) + "]" : join_path(f.path, f.key);
  }
  std::vector<Frame> frames_;
  std::vector<Problem>& out_;
};

// Shortest decimal string that parses back to exactly `v`.
std::string shortest(double v) {
  char buf[64];
  auto res = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, res.ptr);
}

// Degrees for a stored angle such that deg_to_rad(degrees) == rad exactly, so
// load -> save -> load is the identity. Any angle that came from a JSON file
// has such a value (its own); among the candidates a few ulps around
// rad_to_deg(rad) we keep the shortest decimal, so 30 degrees saves as 30.
double degrees_for(double rad) {
  const double d0 = rad_to_deg(rad);
  double best = d0;
  size_t best_len = std::numeric_limits<size_t>::max();
  for (int dir : {1, -1}) {
    double d = d0;
    for (int k = 0; k < 64; ++k) {
      if (deg_to_rad(d) == rad) {
        const size_t len = shortest(d).size();
        if (len < best_len) best_len = len, best = d;
      }
      d = std::nextafter(d, dir > 0 ? std::numeric_limits<double>::infinity()
                                    : -std::numeric_limits<double>::infinity());
    }
  }
  return best;
}

Json vec2_json(Vec2 v) { return Json::array({v.x, v.y}); }

Json team_json(const TeamParams& t) {
  Json j;
  j["size"] = t.size;
  j["recon"] = t.recon;
  j["formation"] = name_of(kFormationNames, t.formation);
  j["spawn_center"] = t.spawn_center ? vec2_json(*t.spawn_center) : Json(nullptr);
  j["spawn_radius"] = t.spawn_radius;
  j["spacing"] = t.spacing;
  j["policy"] = t.policy;
  return j;
}

Json uav_json(const UavTypeParams& u) {
  Json j;
  j["max_speed"] = u.max_speed;
  j["min_speed"] = u.min_speed;
  j["hit_points"] = u.hit_points;
  j["max_turn_deg"] = degrees_for(u.max_turn);
  j["radar_range"] = u.radar_range;
  return j;
}

}  // namespace

ScenarioLoad parse_scenario(const std::string& json_text, const std::string& source) {
  (void)source;  // messages carry JSON paths; the caller prefixes the file (format_problem)
  ScenarioLoad result;
  Json doc;
  std::vector<Problem> duplicates;
  try {
    doc = Json::parse(json_text, DuplicateKeyFinder(duplicates));
  } catch (const nlohmann::json::parse_error& e) {
    auto [line, col] = line_col(json_text, e.byte == 0 ? 0 : e.byte - 1);
    // nlohmann's message starts "[json.exception.parse_error.101] parse error at
    // line L, column C: ..."; keep only the part after our own position.
    std::string what = e.what();
    if (auto p = what.find(": "); p != std::string::npos) what = what.substr(p + 2);
    result.problems.push_back(
        {"line " + std::to_string(line) + ", column " + std::to_string(col), "invalid JSON: " + what});
    return result;
  } catch (const DuplicateKeyFinder::TooDeep&) {
    result.problems.push_back({"", "invalid scenario: JSON nested deeper than " +
                                       std::to_string(DuplicateKeyFinder::kMaxDepth) + " levels"});
    return result;
  } catch (const std::exception& e) {
    result.problems.push_back({"", std::string("invalid JSON: ") + e.what()});
    return result;
  }
  result.problems = std::move(duplicates);
  Scenario s;
  Reader r(result.problems);
  try {
    read_document(r, doc, s);
  } catch (const std::exception& e) {
    // Reader checks every type before converting, so this is a bug guard only.
    result.problems.push_back({"", std::string("internal error while reading: ") + e.what()});
    return result;
  }
  // A field whose type was wrong kept its default and so cannot fail again, but
  // the container holding it can (a polygon that lost a vertex). Drop semantic
  // problems about a path that already has a read problem inside it; everything
  // else is reported, in a stable order (reading order, then rules).
  const size_t read_count = result.problems.size();
  for (Problem& p : validate_scenario(s)) {
    bool covered = false;
    for (size_t i = 0; i < read_count && !covered; ++i) {
      const std::string& rp = result.problems[i].path;
      covered = rp.size() > p.path.size() && rp.compare(0, p.path.size(), p.path) == 0 &&
                (rp[p.path.size()] == '.' || rp[p.path.size()] == '[');
    }
    if (!covered) result.problems.push_back(std::move(p));
  }
  if (result.problems.empty()) result.scenario = std::move(s);
  return result;
}

ScenarioLoad load_scenario_file(const std::string& path) {
  ScenarioLoad result;
  std::error_code ec;
  const auto st = std::filesystem::status(path, ec);
  if (ec || !std::filesystem::exists(st)) {
    result.problems.push_back({"", "cannot read file: no such file"});
    return result;
  }
  if (!std::filesystem::is_regular_file(st)) {
    result.problems.push_back({"", "cannot read file: not a regular file"});
    return result;
  }
  const auto size = std::filesystem::file_size(path, ec);
  if (!ec && size > kMaxFileBytes) {
    result.problems.push_back({"", "file is too large for a scenario (" + std::to_string(size) + " bytes)"});
    return result;
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    result.problems.push_back({"", std::string("cannot read file: ") + std::strerror(errno)});
    return result;
  }
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) {
    result.problems.push_back({"", "cannot read file: read error"});
    return result;
  }
  return parse_scenario(ss.str(), path);
}

std::string scenario_to_json(const Scenario& s) {
  Json j;
  j["format"] = kFormat;
  j["version"] = kVersion;
  j["name"] = s.name;
  j["description"] = s.description;
  j["map"] = Json{{"width", s.map_size.x}, {"height", s.map_size.y}};
  j["max_steps"] = s.max_steps;
  Json islands = Json::array();
  for (const Island& is : s.islands) {
    Json ij;
    ij["name"] = is.name;
    ij["shape"] = name_of(kShapeNames, is.shape);
    ij["center"] = vec2_json(is.center);
    ij["size"] = vec2_json(is.size);
    ij["rotation_deg"] = degrees_for(is.rotation);
    ij["quasi"] = is.quasi;
    ij["quasi_seed"] = is.quasi_seed;
    Json verts = Json::array();
    for (Vec2 v : is.vertices) verts.push_back(vec2_json(v));
    ij["vertices"] = std::move(verts);
    ij["objective"] = is.objective;
    ij["solid"] = is.solid;
    ij["blocks_sight"] = is.blocks_sight;
    islands.push_back(std::move(ij));
  }
  j["islands"] = std::move(islands);
  j["teams"] = Json{{"red", team_json(s.red)}, {"blue", team_json(s.blue)}};
  j["uav"] = Json{{"fighter", uav_json(s.fighter)}, {"recon", uav_json(s.recon)}};
  Json fl;
  fl["max_roll_deg"] = degrees_for(s.flight.max_roll);
  fl["max_roll_rate_deg"] = degrees_for(s.flight.max_roll_rate);
  fl["max_accel"] = s.flight.max_accel;
  j["flight"] = std::move(fl);
  const CombatParams& cb = s.combat;
  Json c;
  c["damage"] = cb.damage;
  c["weapon_range"] = cb.weapon_range;
  c["attack_cone_deg"] = degrees_for(cb.attack_cone);
  c["hit_probability"] = cb.hit_probability;
  c["aim_bias"] = cb.aim_bias;
  c["missiles"] = cb.missiles;
  c["cooldown_steps"] = cb.cooldown_steps;
  c["missile_delay_steps"] = cb.missile_delay_steps;
  c["uav_collisions"] = cb.uav_collisions;
  j["combat"] = std::move(c);
  const EwParams& ew = s.ew;
  Json e;
  e["enabled"] = ew.enabled;
  e["frequencies"] = ew.frequencies;
  e["jam_range"] = ew.jam_range;
  e["jam_sector_deg"] = degrees_for(ew.jam_sector);
  e["spot_factor"] = ew.spot_factor;
  e["barrage_factor"] = ew.barrage_factor;
  e["passive_range"] = ew.passive_range;
  e["hop_period"] = ew.hop_period;
  j["ew"] = std::move(e);
  const SensingParams& sn = s.sensing;
  Json n;
  n["line_of_sight"] = sn.line_of_sight;
  n["fighter_radar_cone_deg"] = degrees_for(sn.fighter_radar_cone);
  n["position_noise"] = sn.position_noise;
  n["bearing_noise_deg"] = degrees_for(sn.bearing_noise);
  n["comm_delay_steps"] = sn.comm_delay_steps;
  j["sensing"] = std::move(n);
  j["capture"] = Json{{"capture_steps", s.capture.capture_steps}, {"decay_steps", s.capture.decay_steps}};
  const RewardParams& rw = s.rewards;
  Json w;
  w["profile"] = name_of(kProfileNames, rw.profile);
  w["allocation"] = name_of(kAllocationNames, rw.allocation);
  w["kill"] = rw.kill;
  w["failed_attack"] = rw.failed_attack;
  w["detect"] = rw.detect;
  w["destroyed"] = rw.destroyed;
  w["survive"] = rw.survive;
  w["capture"] = rw.capture;
  w["assist"] = rw.assist;
  w["win"] = rw.win;
  w["loss"] = rw.loss;
  w["approach"] = rw.approach;
  w["hold"] = rw.hold;
  w["shaping_gamma"] = rw.shaping_gamma;
  j["rewards"] = std::move(w);
  // `replace`: a name typed in the editor with broken UTF-8 must not make saving throw.
  return j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n";
}

bool save_scenario_file(const Scenario& s, const std::string& path, std::string* error) {
  namespace fs = std::filesystem;
  const std::string text = scenario_to_json(s);
  // Write beside the target and rename over it: a crash or a full disk leaves
  // the old file (or none), never a half-written scenario.
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) {
      if (error) *error = path + ": cannot write " + tmp + ": " + std::strerror(errno);
      return false;
    }
    out.write(text.data(), std::streamsize(text.size()));
    out.flush();
    if (!out) {
      if (error) *error = path + ": write failed";
      out.close();
      std::error_code ec;
      fs::remove(tmp, ec);
      return false;
    }
  }
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) {
    if (error) *error = path + ": cannot replace file: " + ec.message();
    fs::remove(tmp, ec);
    return false;
  }
  return true;
}

}  // namespace skyisle::sim
