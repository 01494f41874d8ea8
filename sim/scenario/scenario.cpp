// sim/scenario/scenario.cpp — scenario defaults that depend on other fields, and the
// semantic validation of the rules in docs/scenario-reference.md (the JSON layer
// is scenario_json.cpp). Every rule names the JSON path of the field, so the
// CLI, the editor and the loader all report the same "islands[1].vertices[3]:
// ..." lines.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <string_view>
#include <type_traits>
#include <variant>

#include "sim/scenario/geometry.h"
#include "sim/scenario/scenario.h"
#include "sim/scenario/scenario_fields.h"
#include "sim/scenario/spawn.h"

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

Scenario one_island_scenario(const std::string& name, int per_side, IslandShape shape) {
  Scenario s;
  s.name = name;
  s.red.size = s.blue.size = per_side;
  Island isl;
  isl.shape = shape;
  isl.center = {400, 250};
  isl.size = {160, 100};
  isl.objective = true;
  s.islands.push_back(isl);
  return s;
}

std::string format_problem(const std::string& source, const Problem& p) {
  if (p.path.empty()) return source + ": " + p.message;
  return source + ": " + p.path + ": " + p.message;
}

namespace {

// The simplicity test is O(n^2) and ear clipping O(n^3) worst case; an island
// outline of more than a few hundred points is a mistake, not terrain.
constexpr size_t kMaxPolygonVertices = 256;
constexpr double kMaxCoordinate = 20000.0;  // the largest map side (sim/scenario/scenario_fields.cpp)

std::string num(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

std::string pair_text(Vec2 v) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "[%.10g, %.10g]", v.x, v.y);
  return buf;
}

bool in(const FieldRange& r, double v) { return r.lo_open ? v > r.lo && v <= r.hi : v >= r.lo && v <= r.hi; }

// Range checks of one table row (sim/scenario/scenario_fields.cpp); returns false when
// the value is out of range, so shape checks can be skipped for that island.
template <class S>
bool check_field(std::vector<Problem>& out, const std::string& base, const Field<S>& f, const S& s) {
  if (f.range.none) return true;
  std::string path = base;
  if (!path.empty()) path += '.';
  path += f.key;
  const std::string range = format_range(f.range, false);
  auto scalar = [&](double v, bool integer) {
    if (!std::isfinite(v)) {
      out.push_back({path, "must be a finite number"});
      return false;
    }
    if (f.degrees) {
      // Stored in radians, bounded in the degrees of the file; the slack lets
      // 180 written in JSON pass as pi.
      const double d = rad_to_deg(v), tol = 1e-9;
      const bool ok = (f.range.lo_open ? d > f.range.lo : d >= f.range.lo - tol) && d <= f.range.hi + tol;
      if (!ok) out.push_back({path, "must be in " + range + " degrees, got " + num(d)});
      return ok;
    }
    if (in(f.range, v)) return true;
    out.push_back({path, "must be in " + format_range(f.range, integer) + ", got " + num(v)});
    return false;
  };
  auto vec = [&](const std::string& p, Vec2 v) {
    if (!std::isfinite(v.x) || !std::isfinite(v.y)) {
      out.push_back({p, "must be finite numbers"});
      return false;
    }
    if (in(f.range, v.x) && in(f.range, v.y)) return true;
    out.push_back({p, "each coordinate must be in " + range + ", got " + pair_text(v)});
    return false;
  };
  return std::visit(
      [&](auto m) -> bool {
        using M = decltype(m);
        if constexpr (std::is_same_v<M, double S::*>) {
          return scalar(s.*m, false);
        } else if constexpr (std::is_same_v<M, int S::*>) {
          return scalar(double(s.*m), true);
        } else if constexpr (std::is_same_v<M, Vec2Component<S>>) {
          return scalar(m.axis == 0 ? (s.*m.vec).x : (s.*m.vec).y, false);
        } else if constexpr (std::is_same_v<M, Vec2 S::*>) {
          return vec(path, s.*m);
        } else if constexpr (std::is_same_v<M, std::optional<Vec2> S::*>) {
          return !(s.*m) || vec(path, *(s.*m));
        } else if constexpr (std::is_same_v<M, std::vector<Vec2> S::*>) {
          bool ok = true;
          for (size_t k = 0; k < (s.*m).size(); ++k)
            ok = vec(path + "[" + std::to_string(k) + "]", (s.*m)[k]) && ok;
          return ok;
        } else {
          return true;  // strings, booleans, enums, seeds: no numeric range
        }
      },
      f.member);
}

template <class S>
void check_fields(std::vector<Problem>& out, const std::string& base, const std::vector<Field<S>>& fields,
                  const S& s) {
  for (const Field<S>& f : fields) check_field(out, base, f, s);
}

// Shortest distance from q to the outline's edges (0 when inside).
double distance_to(const Polygon& p, Vec2 q) {
  if (point_in_polygon(p, q)) return 0.0;
  double best = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < p.size(); ++i) {
    const Vec2 a = p[i], b = p[(i + 1) % p.size()];
    const Vec2 ab = b - a;
    const double len2 = dot(ab, ab);
    const double t = len2 > 0.0 ? std::clamp(dot(q - a, ab) / len2, 0.0, 1.0) : 0.0;
    best = std::min(best, length(q - (a + ab * t)));
  }
  return best;
}

void check_team(std::vector<Problem>& out, const Scenario& s, int t, bool map_ok) {
  const TeamParams& tp = s.team(t);
  const std::string base = t == 0 ? "teams.red" : "teams.blue";
  // Each side has recon UAVs (2 in the paper, 4.3); a side with none has no
  // long-range picture, which the rule-based expert and observations assume.
  if (tp.recon >= 1 && tp.size >= 1 && tp.recon > tp.size)
    out.push_back({base + ".recon", "must be <= size (" + std::to_string(tp.size) + "), got " +
                                        std::to_string(tp.recon)});
  if (tp.policy.empty()) out.push_back({base + ".policy", "must not be empty"});
  if (tp.spawn_center && map_ok) {
    const Vec2 p = *tp.spawn_center;
    // Outside the documented coordinate range is reported by the range check.
    const bool in_range = p.x >= 0.0 && p.y >= 0.0 && p.x <= kMaxCoordinate && p.y <= kMaxCoordinate;
    if (in_range && (p.x > s.map_size.x || p.y > s.map_size.y))
      out.push_back({base + ".spawn_center", "(" + num(p.x) + ", " + num(p.y) + ") is outside the map (" +
                                                 num(s.map_size.x) + " x " + num(s.map_size.y) + ")"});
  }
}

// A UAV spawned inside a solid island crashes at step 1, so the spawn area (the
// formation's extent plus the jitter radius around the spawn centre, sim/scenario/spawn.h)
// must keep clear of every solid island.
void check_spawn_clear(std::vector<Problem>& out, const Scenario& s, int t) {
  const TeamParams& tp = s.team(t);
  if (tp.size < 1 || tp.size > 200 || !std::isfinite(tp.spacing) || !std::isfinite(tp.spawn_radius)) return;
  std::vector<Vec2> slots(size_t(tp.size));
  formation_offsets(tp, slots);
  double extent = 0.0;
  for (Vec2 o : slots) extent = std::max(extent, length(o));
  const double reach = extent + tp.spawn_radius;
  const Vec2 c = s.spawn_center(t);
  const std::string base = t == 0 ? "teams.red" : "teams.blue";
  for (size_t i = 0; i < s.islands.size(); ++i) {
    const Island& is = s.islands[i];
    if (!is.solid) continue;
    const Polygon outline = island_outline(is);
    if (!polygon_problem(outline).empty()) continue;  // reported on the island
    const double d = distance_to(outline, c);
    if (d <= reach + tp.spawn_clearance)
      out.push_back({base + ".spawn_center",
                     "spawn area (radius " + num(reach) + " around (" + num(c.x) + ", " + num(c.y) +
                         "): formation extent + spawn_radius) touches solid islands[" + std::to_string(i) +
                         "] (" + num(d) + " u away); UAVs spawned there would crash at once. Move spawn_center "
                         "or the island."});
  }
}

void check_island(std::vector<Problem>& out, const Scenario& s, size_t i, bool map_ok, int& objectives) {
  const Island& is = s.islands[i];
  const std::string base = "islands[" + std::to_string(i) + "]";
  const bool polygon = is.shape == IslandShape::Polygon;
  if (polygon && is.vertices.size() > kMaxPolygonVertices) {
    out.push_back({base + ".vertices", "at most " + std::to_string(kMaxPolygonVertices) + " vertices, got " +
                                           std::to_string(is.vertices.size())});
    return;
  }
  bool ok = true;
  for (const Field<Island>& f : island_fields()) {
    if ((f.applies == Applies::Primitive && polygon) || (f.applies == Applies::Polygon && !polygon)) continue;
    ok = check_field(out, base, f, is) && ok;
  }
  if (!polygon && !is.vertices.empty())
    out.push_back({base + ".vertices", "only used when shape is \"polygon\" (shape is a primitive here)"});
  if (is.objective) {
    ++objectives;
    if (objectives > 1)
      out.push_back({base + ".objective", "only one objective island is supported (islands[" +
                                              std::to_string(s.objective_index()) + "] is already the objective)"});
    // A solid island destroys whoever enters it, so nobody could ever hold it.
    if (is.solid)
      out.push_back({base + ".solid", "an objective island cannot be solid (no unit could enter it to capture)"});
  }
  if (is.blocks_sight && !is.solid)
    out.push_back({base + ".blocks_sight", "needs \"solid\": true (only a solid island cuts radar line of sight)"});
  if (!ok) return;

  const Polygon outline = island_outline(is);
  const PolygonIssue issue = polygon_issue(outline);
  if (!issue.message.empty()) {
    std::string path = base;
    if (polygon) path += issue.vertex >= 0 ? ".vertices[" + std::to_string(issue.vertex) + "]" : ".vertices";
    out.push_back({path, issue.message});
    return;
  }
  if (!map_ok) return;
  const Aabb b = bounds(outline);
  if (b.lo.x < 0.0 || b.lo.y < 0.0 || b.hi.x > s.map_size.x || b.hi.y > s.map_size.y)
    out.push_back({base, "island extends outside the map: spans x " + num(b.lo.x) + ".." + num(b.hi.x) + ", y " +
                             num(b.lo.y) + ".." + num(b.hi.y) + " but the map is " + num(s.map_size.x) + " x " +
                             num(s.map_size.y)});
}

}  // namespace

std::vector<Problem> validate_scenario(const Scenario& s) {
  std::vector<Problem> out;
  // Every documented range first (the field table), then the rules that tie
  // fields together.
  bool map_ok = true;
  for_each_section([&](const auto& sec) {
    const size_t before = out.size();
    check_fields(out, sec.path, *sec.fields, sec.cget(s));
    if (std::string_view(sec.path) == "map") map_ok = out.size() == before;
  });

  int objectives = 0;
  for (size_t i = 0; i < s.islands.size(); ++i) check_island(out, s, i, map_ok, objectives);

  check_team(out, s, 0, map_ok);
  check_team(out, s, 1, map_ok);
  check_spawn_clear(out, s, 0);
  check_spawn_clear(out, s, 1);
  for (const auto& [u, base] : {std::pair{&s.fighter, "uav.fighter"}, std::pair{&s.recon, "uav.recon"}}) {
    if (std::isfinite(u->min_speed) && std::isfinite(u->max_speed) && u->max_speed > 0.0 &&
        u->min_speed > u->max_speed)
      out.push_back({std::string(base) + ".min_speed",
                     "must be <= max_speed (" + num(u->max_speed) + "), got " + num(u->min_speed)});
  }
  const EwParams& ew = s.ew;
  // A spot-jammed radar shrinks more than a barrage-jammed one.
  if (std::isfinite(ew.spot_factor) && std::isfinite(ew.barrage_factor) && ew.spot_factor > ew.barrage_factor)
    out.push_back({"ew.spot_factor", "must be <= barrage_factor (" + num(ew.barrage_factor) +
                                         "): spot jamming shrinks radar range more than barrage, got " +
                                         num(ew.spot_factor)});
  return out;
}

}  // namespace skyisle::sim
