// sim/scenario.cpp — scenario defaults that depend on other fields, and the
// semantic validation of SPEC section 2 (the JSON layer is scenario_json.cpp).
// Every rule names the JSON path of the field, so the CLI, the editor and the
// loader all report the same "islands[1].vertices[3]: ..." lines (SPEC 3).
#include <cmath>
#include <cstdio>
#include <string>

#include "sim/geometry.h"
#include "sim/scenario.h"

namespace skyisle::sim {

Vec2 Scenario::spawn_center(int t) const {
  const TeamParams& tp = team(t);
  if (tp.spawn_center) return *tp.spawn_center;
  // Paper 4.3: red starts on the left, blue mirror-identically on the right.
  const double x = t == 0 ? map_size.x / 8.0 : map_size.x * 7.0 / 8.0;
  return {x, map_size.y / 2.0};
}

int Scenario::objective_index() const {
  for (size_t i = 0; i < islands.size(); ++i)
    if (islands[i].objective) return int(i);
  return -1;
}

std::string format_problem(const std::string& source, const Problem& p) {
  if (p.path.empty()) return source + ": " + p.message;
  return source + ": " + p.path + ": " + p.message;
}

namespace {

// Upper bounds that protect buffers reserved at init, not physics: the arena
// reserves per-unit and per-frequency tables once (no allocation in the step).
constexpr int kMaxTeamSize = 200;
constexpr int kMaxFrequencies = 64;
constexpr int kMaxCommDelay = 1000;
constexpr double kMaxQuasi = 0.3;  // SPEC 2: quasi 0..0.3
// The simplicity test is O(n^2) and ear clipping O(n^3) worst case; an island
// outline of more than a few hundred points is a mistake, not terrain.
constexpr size_t kMaxPolygonVertices = 256;

std::string num(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

class Checker {
 public:
  explicit Checker(std::vector<Problem>& out) : out_(out) {}

  void add(const std::string& path, const std::string& msg) { out_.push_back({path, msg}); }

  bool finite(const std::string& path, double v) {
    if (std::isfinite(v)) return true;
    add(path, "must be a finite number");
    return false;
  }
  void positive(const std::string& path, double v) {
    if (finite(path, v) && !(v > 0.0)) add(path, "must be > 0, got " + num(v));
  }
  void non_negative(const std::string& path, double v) {
    if (finite(path, v) && v < 0.0) add(path, "must be >= 0, got " + num(v));
  }
  // Closed interval [lo, hi].
  void in_range(const std::string& path, double v, double lo, double hi) {
    if (finite(path, v) && (v < lo || v > hi))
      add(path, "must be in [" + num(lo) + ", " + num(hi) + "], got " + num(v));
  }
  // Angle stored in radians, reported in the degrees the JSON uses: (lo, hi].
  void angle_in(const std::string& path, double rad, double lo_deg, double hi_deg) {
    if (!finite(path, rad)) return;
    const double d = rad_to_deg(rad);
    // Compare in radians against the converted bounds, with an ulp of slack so
    // 180 degrees written in JSON is accepted as pi.
    const double lo = deg_to_rad(lo_deg), hi = deg_to_rad(hi_deg) * (1.0 + 1e-15);
    if (!(rad > lo) || rad > hi)
      add(path, "must be in (" + num(lo_deg) + ", " + num(hi_deg) + "] degrees, got " + num(d));
  }
  void int_at_least(const std::string& path, int v, int lo) {
    if (v < lo) add(path, "must be >= " + std::to_string(lo) + ", got " + std::to_string(v));
  }
  void int_in(const std::string& path, int v, int lo, int hi) {
    if (v < lo || v > hi)
      add(path, "must be in " + std::to_string(lo) + ".." + std::to_string(hi) + ", got " + std::to_string(v));
  }

 private:
  std::vector<Problem>& out_;
};

void check_team(Checker& c, const Scenario& s, int t, bool map_ok) {
  const TeamParams& tp = s.team(t);
  const std::string base = t == 0 ? "teams.red" : "teams.blue";
  c.int_in(base + ".size", tp.size, 1, kMaxTeamSize);
  // SPEC 2: each side has recon UAVs (2 in the paper); a side with none has no
  // long-range picture, which the rule-based expert and observations assume.
  if (tp.recon < 1) {
    c.add(base + ".recon", "must be >= 1 (each side needs a recon UAV; the paper uses 2), got " +
                               std::to_string(tp.recon));
  } else if (tp.recon > tp.size && tp.size >= 1) {
    c.add(base + ".recon", "must be <= size (" + std::to_string(tp.size) + "), got " + std::to_string(tp.recon));
  }
  c.non_negative(base + ".spawn_radius", tp.spawn_radius);
  c.positive(base + ".spacing", tp.spacing);
  if (tp.policy.empty()) c.add(base + ".policy", "must not be empty");
  if (tp.spawn_center && map_ok) {
    const Vec2 p = *tp.spawn_center;
    if (c.finite(base + ".spawn_center", p.x) && c.finite(base + ".spawn_center", p.y) &&
        (p.x < 0.0 || p.y < 0.0 || p.x > s.map_size.x || p.y > s.map_size.y))
      c.add(base + ".spawn_center", "(" + num(p.x) + ", " + num(p.y) + ") is outside the map (" +
                                        num(s.map_size.x) + " x " + num(s.map_size.y) + ")");
  }
}

void check_uav(Checker& c, const UavTypeParams& u, const std::string& base) {
  c.positive(base + ".max_speed", u.max_speed);
  c.positive(base + ".min_speed", u.min_speed);
  if (std::isfinite(u.min_speed) && std::isfinite(u.max_speed) && u.max_speed > 0.0 && u.min_speed > u.max_speed)
    c.add(base + ".min_speed", "must be <= max_speed (" + num(u.max_speed) + "), got " + num(u.min_speed));
  c.positive(base + ".hit_points", u.hit_points);
  c.angle_in(base + ".max_turn_deg", u.max_turn, 0.0, 180.0);
  c.positive(base + ".radar_range", u.radar_range);
}

void check_island(Checker& c, const Scenario& s, size_t i, bool map_ok, int& objectives) {
  const Island& is = s.islands[i];
  const std::string base = "islands[" + std::to_string(i) + "]";
  bool ok = true;
  if (is.shape == IslandShape::Polygon) {
    if (is.vertices.size() > kMaxPolygonVertices) {
      c.add(base + ".vertices", "at most " + std::to_string(kMaxPolygonVertices) + " vertices, got " +
                                    std::to_string(is.vertices.size()));
      return;
    }
    for (size_t k = 0; k < is.vertices.size(); ++k) {
      const std::string vp = base + ".vertices[" + std::to_string(k) + "]";
      ok = c.finite(vp, is.vertices[k].x) && c.finite(vp, is.vertices[k].y) && ok;
    }
  } else {
    ok = c.finite(base + ".center", is.center.x) && c.finite(base + ".center", is.center.y) && ok;
    for (double v : {is.size.x, is.size.y}) {
      if (!c.finite(base + ".size", v)) {
        ok = false;
      } else if (!(v > 0.0)) {
        c.add(base + ".size", "width and height must be > 0, got [" + num(is.size.x) + ", " + num(is.size.y) + "]");
        ok = false;
        break;
      }
    }
    ok = c.finite(base + ".rotation_deg", is.rotation) && ok;
    if (!is.vertices.empty())
      c.add(base + ".vertices", "only used when shape is \"polygon\" (shape is a primitive here)");
  }
  if (!std::isfinite(is.quasi) || is.quasi < 0.0 || is.quasi > kMaxQuasi) {
    c.in_range(base + ".quasi", is.quasi, 0.0, kMaxQuasi);
    ok = false;
  }
  if (is.objective) {
    ++objectives;
    if (objectives > 1)
      c.add(base + ".objective", "only one objective island is supported (islands[" +
                                     std::to_string(s.objective_index()) + "] is already the objective)");
    // A solid island destroys whoever enters it, so nobody could ever hold it.
    if (is.solid) c.add(base + ".solid", "an objective island cannot be solid (no unit could enter it to capture)");
  }
  if (is.blocks_sight && !is.solid)
    c.add(base + ".blocks_sight", "needs \"solid\": true (SPEC 2: a solid island cuts radar line of sight)");
  if (!ok) return;

  const Polygon outline = island_outline(is);
  const PolygonIssue issue = polygon_issue(outline);
  if (!issue.message.empty()) {
    std::string path = base;
    if (is.shape == IslandShape::Polygon)
      path += issue.vertex >= 0 ? ".vertices[" + std::to_string(issue.vertex) + "]" : ".vertices";
    c.add(path, issue.message);
    return;
  }
  if (!map_ok) return;
  const Aabb b = bounds(outline);
  if (b.lo.x < 0.0 || b.lo.y < 0.0 || b.hi.x > s.map_size.x || b.hi.y > s.map_size.y)
    c.add(base, "island extends outside the map: spans x " + num(b.lo.x) + ".." + num(b.hi.x) + ", y " +
                    num(b.lo.y) + ".." + num(b.hi.y) + " but the map is " + num(s.map_size.x) + " x " +
                    num(s.map_size.y));
}

}  // namespace

std::vector<Problem> validate_scenario(const Scenario& s) {
  std::vector<Problem> out;
  Checker c(out);

  const bool map_ok = std::isfinite(s.map_size.x) && std::isfinite(s.map_size.y) && s.map_size.x > 0.0 &&
                      s.map_size.y > 0.0;
  c.positive("map.width", s.map_size.x);
  c.positive("map.height", s.map_size.y);
  c.int_at_least("max_steps", s.max_steps, 1);

  int objectives = 0;
  for (size_t i = 0; i < s.islands.size(); ++i) check_island(c, s, i, map_ok, objectives);

  check_team(c, s, 0, map_ok);
  check_team(c, s, 1, map_ok);
  check_uav(c, s.fighter, "uav.fighter");
  check_uav(c, s.recon, "uav.recon");

  // Flight (paper 3.2): |roll| < 90 deg keeps tan(roll) finite.
  c.angle_in("flight.max_roll_deg", s.flight.max_roll, 0.0, 89.0);
  c.angle_in("flight.max_roll_rate_deg", s.flight.max_roll_rate, 0.0, 180.0);
  c.positive("flight.max_accel", s.flight.max_accel);

  const CombatParams& cb = s.combat;
  c.positive("combat.damage", cb.damage);
  c.positive("combat.weapon_range", cb.weapon_range);
  c.angle_in("combat.attack_cone_deg", cb.attack_cone, 0.0, 180.0);
  c.in_range("combat.hit_probability", cb.hit_probability, 0.0, 1.0);
  // aim_bias < 1 would make the falloff a gain, pushing p above hit_probability.
  if (c.finite("combat.aim_bias", cb.aim_bias) && cb.aim_bias < 1.0)
    c.add("combat.aim_bias", "must be >= 1 (1 = no range falloff), got " + num(cb.aim_bias));
  c.int_at_least("combat.missiles", cb.missiles, 0);
  c.int_at_least("combat.cooldown_steps", cb.cooldown_steps, 0);
  c.int_at_least("combat.missile_delay_steps", cb.missile_delay_steps, 0);

  const EwParams& ew = s.ew;
  c.int_in("ew.frequencies", ew.frequencies, 1, kMaxFrequencies);
  c.non_negative("ew.jam_range", ew.jam_range);
  c.angle_in("ew.jam_sector_deg", ew.jam_sector, 0.0, 180.0);
  c.in_range("ew.spot_factor", ew.spot_factor, 0.0, 1.0);
  c.in_range("ew.barrage_factor", ew.barrage_factor, 0.0, 1.0);
  // SPEC 2: a spot-jammed radar shrinks more than a barrage-jammed one.
  if (std::isfinite(ew.spot_factor) && std::isfinite(ew.barrage_factor) && ew.spot_factor > ew.barrage_factor)
    c.add("ew.spot_factor", "must be <= barrage_factor (" + num(ew.barrage_factor) +
                                "): spot jamming shrinks radar range more than barrage (SPEC 2), got " +
                                num(ew.spot_factor));
  c.non_negative("ew.passive_range", ew.passive_range);
  c.int_at_least("ew.hop_period", ew.hop_period, 1);

  const SensingParams& sn = s.sensing;
  c.angle_in("sensing.fighter_radar_cone_deg", sn.fighter_radar_cone, 0.0, 180.0);
  c.non_negative("sensing.position_noise", sn.position_noise);
  if (c.finite("sensing.bearing_noise_deg", sn.bearing_noise) && sn.bearing_noise < 0.0)
    c.add("sensing.bearing_noise_deg", "must be >= 0, got " + num(rad_to_deg(sn.bearing_noise)));
  c.int_in("sensing.comm_delay_steps", sn.comm_delay_steps, 0, kMaxCommDelay);

  c.int_at_least("capture.capture_steps", s.capture.capture_steps, 1);
  c.int_at_least("capture.decay_steps", s.capture.decay_steps, 1);

  const RewardParams& r = s.rewards;
  c.finite("rewards.kill", r.kill);
  c.finite("rewards.failed_attack", r.failed_attack);
  c.finite("rewards.detect", r.detect);
  c.finite("rewards.destroyed", r.destroyed);
  c.finite("rewards.survive", r.survive);
  c.finite("rewards.capture", r.capture);
  c.finite("rewards.assist", r.assist);
  c.finite("rewards.win", r.win);
  c.finite("rewards.loss", r.loss);
  c.finite("rewards.approach", r.approach);
  c.finite("rewards.hold", r.hold);
  if (c.finite("rewards.shaping_gamma", r.shaping_gamma) && (r.shaping_gamma < 0.0 || r.shaping_gamma > 1.0))
    c.add("rewards.shaping_gamma", "must be in [0, 1], got " + num(r.shaping_gamma));
  return out;
}

}  // namespace skyisle::sim
