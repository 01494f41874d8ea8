// sim/world/arena.cpp — one battle: the Box2D world plus every rule of the world
// (README "The world").
//
// Order of one step (all of it on buffers reserved at construction/reset):
//   1. cooldowns tick; radar and jammer settings are taken from the actions;
//   2. combat on the state at the start of the step: every
//      attack of both sides is validated against the team picture the policies
//      observed, then due missiles resolve together, damage is summed and deaths
//      are applied only afterwards, so slot order never favours red;
//   3. flight (flight.h) sets each alive body's velocity; one b2World::Step;
//      positions are read back and clamped inside the map walls (slide, never
//      destroyed); a UAV overlapping solid terrain crashes (Crash + Destroyed);
//   4. electronic warfare (electronic_warfare.h) gives each radar its effective
//      range; radars detect (sensing.h, optional line of sight by ray casts,
//      Box2D broad-phase queries for large teams); the team picture is the union,
//      with position noise and comm delay when configured; passive receivers;
//   5. capture progress (capture.h); 6. termination / truncation / outcome;
//   7. rewards (rewards.h) and metric counters.
#include "sim/world/arena.h"

#include <box2d/box2d.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "sim/world/box2d_scale.h"
#include "sim/world/capture.h"
#include "sim/world/combat.h"
#include "sim/world/electronic_warfare.h"
#include "sim/world/flight.h"
#include "sim/scenario/geometry.h"
#include "sim/world/observation_writer.h"
#include "sim/world/rewards.h"
#include "sim/world/sensing.h"
#include "sim/scenario/spawn.h"

namespace skyisle::sim {

namespace {

// Fixture user data: kind in the high bits, index (uav slot / island) below.
enum FixtureKind : uintptr_t { kNone = 0, kUav = 1, kWall = 2, kSolid = 3, kObjective = 4, kSightOnly = 5 };
constexpr uintptr_t kKindShift = 24;
uintptr_t tag(FixtureKind k, int index) { return (uintptr_t(k) << kKindShift) | uintptr_t(index); }
FixtureKind kind_of(b2Fixture* f) {
  return FixtureKind(f->GetUserData().pointer >> kKindShift);
}
int index_of(b2Fixture* f) {
  return int(f->GetUserData().pointer & ((uintptr_t(1) << kKindShift) - 1));
}

// Collision categories: UAV-UAV contacts only when combat.uav_collisions.
constexpr uint16 kCatUav = 0x1, kCatWall = 0x2, kCatTerrain = 0x4, kCatZone = 0x8;

// Team size above which sensing uses Box2D broad-phase queries (b2World::QueryAABB)
// instead of all pairs: below it the all-pairs loop is cheaper than tree walks.
constexpr int kBroadPhaseTeamSize = 16;

struct PendingShot {
  int16_t shooter = 0;   // uav slot
  int16_t target = 0;    // uav slot
  int resolve_step = 0;
  float distance = 0;    // at launch (hit chance falloff, combat.h)
};

struct UavQuery final : b2QueryCallback {
  int team = 0;                       // collect UAVs of this team
  std::vector<int>* out = nullptr;
  const std::vector<UavState>* uavs = nullptr;
  bool ReportFixture(b2Fixture* f) override {
    if (kind_of(f) == kUav) {
      const int s = index_of(f);
      if ((*uavs)[size_t(s)].team == team) out->push_back(s);
    }
    return true;
  }
};

struct SightRay final : b2RayCastCallback {
  bool blocked = false;
  float ReportFixture(b2Fixture* f, const b2Vec2&, const b2Vec2&, float) override {
    const FixtureKind k = kind_of(f);
    const bool sight = (k == kSolid || k == kSightOnly) &&
                       (f->GetFilterData().groupIndex == 1);  // groupIndex 1 marks blocks_sight
    if (sight) {
      blocked = true;
      return 0.0f;  // terminate
    }
    return -1.0f;   // ignore this fixture, continue
  }
};

struct TerrainQuery final : b2QueryCallback {
  const b2Shape* shape = nullptr;
  b2Transform xf;
  bool hit = false;
  bool ReportFixture(b2Fixture* f) override {
    if (kind_of(f) != kSolid) return true;
    if (b2TestOverlap(shape, 0, f->GetShape(), 0, xf, f->GetBody()->GetTransform())) {
      hit = true;
      return false;
    }
    return true;
  }
};

Vec2 polygon_centroid(const Polygon& p) {
  double a = 0, cx = 0, cy = 0;
  for (size_t i = 0; i < p.size(); ++i) {
    const Vec2 u = p[i], v = p[(i + 1) % p.size()];
    const double c = cross(u, v);
    a += c;
    cx += (u.x + v.x) * c;
    cy += (u.y + v.y) * c;
  }
  if (std::abs(a) < 1e-12) return p.empty() ? Vec2{} : p[0];
  return {cx / (3.0 * a), cy / (3.0 * a)};
}

int16_t clamp_step(int s) { return int16_t(std::min(s, 32767)); }

}  // namespace

int WorldState::alive_count(int team) const {
  int n = 0;
  for (int u = 0; u < team_size[team]; ++u) n += uav(team, u).alive ? 1 : 0;
  return n;
}

struct Arena::Impl {
  Scenario sc;
  WorldState ws;
  Rng rng;
  uint64_t seed = 0;
  int n_uavs = 0;
  int stride = 0;  // max team size: row length of the per-uav x enemy matrices
  int K = 10;

  std::unique_ptr<b2World> world;
  std::vector<b2Body*> bodies;
  bool has_solid = false, has_sight = false;

  int objective = -1;
  Polygon objective_outline;
  Aabb objective_box{};
  Vec2 objective_center;
  std::vector<Polygon> outlines;   // island outlines (map coords)
  std::vector<std::vector<Polygon>> pieces;  // convex pieces per island

  ObservationLayout layouts[2][2];  // [team][UavType]

  // Per-step scratch, sized once.
  std::vector<uint8_t> det_prev, det_now;  // [slot * stride + enemy]: own radar detection
  std::vector<uint8_t> inside;             // per slot
  std::vector<uint8_t> killed_now;         // per slot
  std::vector<float> raw;                  // per slot
  std::vector<float> potential;            // per slot: reward shaping Phi(s) (sim/world/rewards.h)
  std::vector<float> jam;                  // per slot: EW factor on its radar
  std::vector<int16_t> jam_by;             // per slot: slot of the strongest jammer
  std::vector<double> cos_h, sin_h;        // per slot: heading direction this step
  std::vector<float> track_dir[2];         // per team, per enemy: cos, sin of track heading
  std::vector<PendingShot> shots;
  std::vector<int> query_hits;
  std::vector<SpawnPose> spawn_red, spawn_blue;
  std::vector<std::vector<Track>> ring[2];  // comm-delay ring of fresh pictures
  int ring_head = 0;
  CaptureTracker capture;

  struct Counters {
    int kills = 0, losses = 0, shots = 0, hits = 0, failed = 0, detections = 0;
  } cnt[2];

  explicit Impl(const Scenario& s);
  void build_world();
  void reset(uint64_t seed);
  void step(std::span<const UavAction> actions);
  void run_combat(std::span<const UavAction> actions);
  void run_flight(std::span<const UavAction> actions);
  void run_sensing();
  void count_inside(int in_count[2]);
  void update_capture();
  void finish_step();
  void kill(int slot);
  void push(EventType type, int slot, int target_slot_or_unit, float value, bool target_is_slot);
  RewardInputs reward_inputs() {
    RewardInputs in;
    in.has_objective = objective >= 0;
    in.objective = objective_center;
    in.diagonal = std::max(1.0, std::hypot(sc.map_size.x, sc.map_size.y));
    in.potential = std::span<float>(potential);
    return in;
  }
  ObjectiveView objective_view() const {
    return {objective >= 0, objective_center, std::span<const uint8_t>(inside)};
  }
  const UavTypeParams& params(const UavState& u) const { return sc.uav(u.type); }
  int team_of(int slot) const { return slot < ws.team_size[0] ? 0 : 1; }
  int unit_of(int slot) const { return slot < ws.team_size[0] ? slot : slot - ws.team_size[0]; }
};

Arena::Impl::Impl(const Scenario& s) : sc(s) {
  const auto problems = validate_scenario(sc);
  if (!problems.empty()) {
    std::string msg = "invalid scenario '" + sc.name + "':";
    for (const auto& p : problems) msg += "\n  " + p.path + ": " + p.message;
    throw std::invalid_argument(msg);
  }
  K = std::max(1, sc.ew.frequencies);
  ws.team_size[0] = sc.red.size;
  ws.team_size[1] = sc.blue.size;
  n_uavs = sc.red.size + sc.blue.size;
  stride = std::max(sc.red.size, sc.blue.size);
  ws.uavs.resize(size_t(n_uavs));
  ws.tracks[0].resize(size_t(sc.blue.size));
  ws.tracks[1].resize(size_t(sc.red.size));
  ws.reward.assign(size_t(n_uavs), 0.0f);
  ws.episode_reward.assign(size_t(n_uavs), 0.0f);
  // Upper bound of events in one step (see push sites): detections 2*N0*N1,
  // jams, shots/invalid, kills, destroyed, crashes (<= n each), missile
  // resolutions (<= all missiles), one capture.
  const size_t total_missiles = size_t(n_uavs) * size_t(std::max(0, sc.combat.missiles));
  ws.events.reserve(2 * size_t(sc.red.size) * size_t(sc.blue.size) + 6 * size_t(n_uavs) +
                    total_missiles + 8);
  for (int t = 0; t < 2; ++t)
    for (int ty = 0; ty < 2; ++ty) layouts[t][ty] = make_observation_layout(sc, t, UavType(ty));

  det_prev.assign(size_t(n_uavs * stride), 0);
  det_now.assign(size_t(n_uavs * stride), 0);
  inside.assign(size_t(n_uavs), 0);
  killed_now.assign(size_t(n_uavs), 0);
  raw.assign(size_t(n_uavs), 0.0f);
  potential.assign(size_t(n_uavs), 0.0f);
  jam.assign(size_t(n_uavs), 1.0f);
  jam_by.assign(size_t(n_uavs), -1);
  cos_h.assign(size_t(n_uavs), 1.0);
  sin_h.assign(size_t(n_uavs), 0.0);
  track_dir[0].assign(2 * size_t(sc.blue.size), 0.0f);
  track_dir[1].assign(2 * size_t(sc.red.size), 0.0f);
  shots.reserve(total_missiles + 1);
  query_hits.reserve(size_t(n_uavs));
  spawn_red.resize(size_t(sc.red.size));
  spawn_blue.resize(size_t(sc.blue.size));
  const int ring_size = std::max(0, sc.sensing.comm_delay_steps) + 1;
  for (int t = 0; t < 2; ++t) ring[t].assign(size_t(ring_size), ws.tracks[t]);

  objective = sc.objective_index();
  outlines.reserve(sc.islands.size());
  pieces.reserve(sc.islands.size());
  for (size_t i = 0; i < sc.islands.size(); ++i) {
    const Island& isl = sc.islands[i];
    outlines.push_back(island_outline(isl));
    const std::string why = polygon_problem(outlines.back());
    if (!why.empty())
      throw std::invalid_argument("scenario '" + sc.name + "': islands[" + std::to_string(i) +
                                  "]: " + why);
    const bool needs_body = isl.solid || isl.blocks_sight || int(i) == objective;
    pieces.push_back(needs_body ? convex_pieces(outlines.back()) : std::vector<Polygon>{});
    for (const Polygon& p : pieces.back())
      if (p.size() < 3 || p.size() > size_t(b2_maxPolygonVertices))
        throw std::invalid_argument("scenario '" + sc.name + "': islands[" + std::to_string(i) +
                                    "]: convex piece with " + std::to_string(p.size()) +
                                    " vertices (Box2D takes 3..8)");
    has_solid = has_solid || isl.solid;
    has_sight = has_sight || isl.blocks_sight;
  }
  if (objective >= 0) {
    objective_outline = outlines[size_t(objective)];
    objective_box = bounds(objective_outline);
    objective_center = polygon_centroid(objective_outline);
  }
  bodies.assign(size_t(n_uavs), nullptr);
}

// The world is rebuilt at every reset: Box2D's broad-phase tree and contact
// list depend on their history, so re-creating them makes reset(seed) give the
// same trajectory whatever ran before (determinism: `skyisle replay verify`
// re-simulates a recorded battle bit for bit).
// This allocates, but only at reset, never in step().
void Arena::Impl::build_world() {
  world = std::make_unique<b2World>(b2Vec2(0.0f, 0.0f));
  world->SetAllowSleeping(false);
  // Moves are <= 0.6 m per step against thick islands; the map walls are also
  // enforced by clamping, so continuous collision (TOI) is not needed — except
  // for optional UAV-UAV collisions: head-on UAVs close up to 1.2 m per step,
  // more than two 0.3 m radii, so they are bullets then (costly, off by default).
  world->SetContinuousPhysics(sc.combat.uav_collisions);
  const float W = to_b2(sc.map_size.x), H = to_b2(sc.map_size.y);

  b2BodyDef wall_def;
  b2Body* walls = world->CreateBody(&wall_def);
  const b2Vec2 corners[4] = {{0, 0}, {W, 0}, {W, H}, {0, H}};
  for (int i = 0; i < 4; ++i) {
    b2EdgeShape edge;
    edge.SetTwoSided(corners[i], corners[(i + 1) % 4]);
    b2FixtureDef fd;
    fd.shape = &edge;
    fd.friction = 0.0f;
    fd.filter.categoryBits = kCatWall;
    fd.filter.maskBits = kCatUav;
    fd.userData.pointer = tag(kWall, i);
    walls->CreateFixture(&fd);
  }

  for (size_t i = 0; i < sc.islands.size(); ++i) {
    if (pieces[i].empty()) continue;
    const Island& isl = sc.islands[i];
    b2BodyDef bd;
    b2Body* body = world->CreateBody(&bd);
    FixtureKind kind = isl.solid ? kSolid : (int(i) == objective ? kObjective : kSightOnly);
    for (const Polygon& piece : pieces[i]) {
      b2Vec2 pts[b2_maxPolygonVertices];
      for (size_t k = 0; k < piece.size(); ++k) pts[k] = {to_b2(piece[k].x), to_b2(piece[k].y)};
      b2PolygonShape shape;
      shape.Set(pts, int32(piece.size()));
      b2FixtureDef fd;
      fd.shape = &shape;
      fd.friction = 0.0f;
      fd.isSensor = !isl.solid;
      fd.filter.categoryBits = isl.solid ? kCatTerrain : kCatZone;
      // Sight-only sensors never need contacts (ray casts ignore filters).
      fd.filter.maskBits = kind == kSightOnly ? 0 : kCatUav;
      fd.filter.groupIndex = isl.blocks_sight ? 1 : 0;
      fd.userData.pointer = tag(kind, int(i));
      body->CreateFixture(&fd);
    }
  }

  b2CircleShape circle;
  circle.m_radius = to_b2(kUavRadius);
  for (int s = 0; s < n_uavs; ++s) {
    const UavState& u = ws.uavs[size_t(s)];
    b2BodyDef bd;
    bd.type = b2_dynamicBody;
    bd.fixedRotation = true;  // heading comes from the flight model, not Box2D
    bd.position = {to_b2(u.x), to_b2(u.y)};
    bd.allowSleep = false;
    bd.bullet = sc.combat.uav_collisions;
    b2Body* body = world->CreateBody(&bd);
    b2FixtureDef fd;
    fd.shape = &circle;
    fd.density = 1.0f;
    fd.friction = 0.0f;  // slide along walls
    fd.restitution = 0.0f;
    fd.filter.categoryBits = kCatUav;
    fd.filter.maskBits = kCatWall | kCatTerrain | kCatZone | (sc.combat.uav_collisions ? kCatUav : 0);
    fd.filter.groupIndex = 0;
    fd.userData.pointer = tag(kUav, s);
    body->CreateFixture(&fd);
    bodies[size_t(s)] = body;
  }
}

void Arena::Impl::reset(uint64_t episode_seed) {
  seed = episode_seed;
  rng.seed(episode_seed);
  ws.step = 0;
  ws.events.clear();
  std::fill(ws.reward.begin(), ws.reward.end(), 0.0f);
  std::fill(ws.episode_reward.begin(), ws.episode_reward.end(), 0.0f);
  ws.capture_holder = -1;
  ws.capture_progress = 0;
  ws.contested = false;
  ws.captured_by = -1;
  ws.terminated = ws.truncated = false;
  ws.end_reason = EndReason::None;
  ws.winner = -1;
  capture.reset(sc.capture.capture_steps, sc.capture.decay_steps);
  for (auto& c : cnt) c = Counters{};
  shots.clear();
  std::fill(det_prev.begin(), det_prev.end(), 0);
  std::fill(det_now.begin(), det_now.end(), 0);
  std::fill(inside.begin(), inside.end(), 0);
  for (int t = 0; t < 2; ++t) {
    for (auto& pic : ring[t]) std::fill(pic.begin(), pic.end(), Track{});
    std::fill(ws.tracks[t].begin(), ws.tracks[t].end(), Track{});
  }
  ring_head = 0;

  spawn_poses(sc, rng, kUavRadius + 1.0, spawn_red, spawn_blue);
  for (int s = 0; s < n_uavs; ++s) {
    const int t = team_of(s), unit = unit_of(s);
    const TeamParams& tp = sc.team(t);
    const SpawnPose& p = t == 0 ? spawn_red[size_t(unit)] : spawn_blue[size_t(unit)];
    UavState& u = ws.uavs[size_t(s)];
    u = UavState{};
    u.type = is_recon_slot(tp, unit) ? UavType::Recon : UavType::Fighter;
    const UavTypeParams& up = params(u);
    u.team = uint8_t(t);
    u.alive = true;
    u.x = float(p.pos.x);
    u.y = float(p.pos.y);
    u.heading = float(p.heading);
    u.roll = 0;
    // Cruise at mid speed so thrust can both accelerate and slow down (ours).
    u.speed = float(0.5 * (up.min_speed + up.max_speed));
    u.hp = float(up.hit_points);
    u.missiles = int16_t(u.type == UavType::Fighter ? sc.combat.missiles : 0);
    u.cooldown = 0;
    u.radar = 0;
    u.jammer = 0;
    u.radar_range = 0;
    u.death_step = -1;
  }
  build_world();
  int in_count[2];
  count_inside(in_count);  // inside flags for the first observation; no progress yet
  reset_potential(sc.rewards, ws, reward_inputs(), std::span<float>(potential));
}

void Arena::Impl::push(EventType type, int slot, int target, float value, bool target_is_slot) {
  Event e;
  e.type = type;
  e.team = uint8_t(team_of(slot));
  e.unit = int16_t(unit_of(slot));
  e.target = int16_t(target < 0 ? -1 : (target_is_slot ? unit_of(target) : target));
  e.value = value;
  ws.events.push_back(e);  // capacity reserved for the worst case in the constructor
}

void Arena::Impl::kill(int slot) {
  UavState& u = ws.uavs[size_t(slot)];
  u.alive = false;
  u.radar = 0;
  u.jammer = 0;
  u.radar_range = 0;
  u.death_step = clamp_step(ws.step);
  bodies[size_t(slot)]->SetEnabled(false);
  cnt[team_of(slot)].losses++;
}

void Arena::Impl::run_combat(std::span<const UavAction> actions) {
  const CombatParams& c = sc.combat;
  // Validate every attack on the start-of-step state.
  for (int s = 0; s < n_uavs; ++s) {
    UavState& a = ws.uavs[size_t(s)];
    const int attack = actions[size_t(s)].attack;
    const int t = team_of(s), et = other_team(t);
    const int ne = ws.team_size[et];
    const bool in_slots = attack >= 1 && attack <= ne;
    const UavState* target = in_slots ? &ws.uav(et, attack - 1) : nullptr;
    const Track* track = in_slots ? &ws.tracks[t][size_t(attack - 1)] : nullptr;
    const AttackCheck check = check_attack(a, attack, ne, target, track, c);
    if (check == AttackCheck::None) continue;
    if (check != AttackCheck::Valid) {
      push(EventType::InvalidAttack, s, in_slots ? attack - 1 : -1, float(int(check)), false);
      cnt[t].failed++;
      continue;
    }
    const int ts = ws.slot(et, attack - 1);
    const double d = std::hypot(double(target->x) - a.x, double(target->y) - a.y);
    a.missiles--;
    a.cooldown = int16_t(c.cooldown_steps);
    shots.push_back({int16_t(s), int16_t(ts), ws.step + std::max(0, c.missile_delay_steps), float(d)});
    push(EventType::Shot, s, ts, float(d), true);
    cnt[t].shots++;
  }
  // Resolve due missiles together: hits on targets alive at the start of the
  // step, damage summed, deaths applied after the loop (simultaneous).
  std::fill(killed_now.begin(), killed_now.end(), 0);
  size_t keep = 0;
  for (size_t i = 0; i < shots.size(); ++i) {
    const PendingShot sh = shots[i];
    if (sh.resolve_step > ws.step) {
      shots[keep++] = sh;
      continue;
    }
    UavState& tgt = ws.uavs[size_t(sh.target)];
    const int t = team_of(sh.shooter);
    const double p = hit_chance(sh.distance, c);
    // One draw per resolved missile, in launch order (deterministic).
    const bool hit = tgt.alive && rng.uniform_double() < p;
    if (!hit) {
      push(EventType::Miss, sh.shooter, sh.target, 0.0f, true);
      cnt[t].failed++;
      continue;
    }
    push(EventType::Hit, sh.shooter, sh.target, float(c.damage), true);
    cnt[t].hits++;
    tgt.hp -= float(c.damage);
    if (tgt.hp <= 0.0f && !killed_now[size_t(sh.target)]) {
      killed_now[size_t(sh.target)] = 1;
      push(EventType::Kill, sh.shooter, sh.target, 0.0f, true);
      push(EventType::Destroyed, sh.target, sh.shooter, 0.0f, true);
      cnt[t].kills++;
    }
  }
  shots.resize(keep);  // shrinking never allocates
  for (int s = 0; s < n_uavs; ++s)
    if (killed_now[size_t(s)]) kill(s);
}

void Arena::Impl::run_flight(std::span<const UavAction> actions) {
  for (int s = 0; s < n_uavs; ++s) {
    UavState& u = ws.uavs[size_t(s)];
    if (!u.alive) continue;
    const UavAction& a = actions[size_t(s)];
    const Vec2 v = advance_flight(u, a.roll_rate, a.thrust, params(u), sc.flight);
    // u/step -> m/s at time step 1 s (box2d_scale.h).
    bodies[size_t(s)]->SetLinearVelocity({to_b2(v.x), to_b2(v.y)});
  }
  world->Step(kBox2dTimeStep, 1, 1);
  const double lo_x = kUavRadius, hi_x = sc.map_size.x - kUavRadius;
  const double lo_y = kUavRadius, hi_y = sc.map_size.y - kUavRadius;
  b2CircleShape circle;
  circle.m_radius = to_b2(kUavRadius);
  for (int s = 0; s < n_uavs; ++s) {
    UavState& u = ws.uavs[size_t(s)];
    if (!u.alive) continue;
    b2Body* body = bodies[size_t(s)];
    const b2Vec2 p = body->GetPosition();
    double x = from_b2(p.x), y = from_b2(p.y);
    // Map edge is a wall: stay inside, slide along it.
    if (x < lo_x || x > hi_x || y < lo_y || y > hi_y) {
      x = std::clamp(x, lo_x, hi_x);
      y = std::clamp(y, lo_y, hi_y);
      body->SetTransform({to_b2(x), to_b2(y)}, 0.0f);
    }
    u.x = float(x);
    u.y = float(y);
    if (has_solid) {
      TerrainQuery q;
      q.shape = &circle;
      q.xf = body->GetTransform();
      b2AABB box;
      const float r = circle.m_radius;
      box.lowerBound = q.xf.p - b2Vec2(r, r);
      box.upperBound = q.xf.p + b2Vec2(r, r);
      world->QueryAABB(&q, box);
      if (q.hit) {
        push(EventType::Crash, s, -1, 0.0f, false);
        push(EventType::Destroyed, s, -1, 0.0f, false);
        kill(s);
      }
    }
  }
}

void Arena::Impl::run_sensing() {
  const EwParams& ew = sc.ew;
  const SensingParams& sp = sc.sensing;
  for (int s = 0; s < n_uavs; ++s) {
    const UavState& u = ws.uavs[size_t(s)];
    if (!u.alive) continue;
    cos_h[size_t(s)] = std::cos(double(u.heading));
    sin_h[size_t(s)] = std::sin(double(u.heading));
  }
  // Electronic warfare (electronic_warfare.h): strongest jammer on each radar.
  strongest_jammers(ws, cos_h.data(), sin_h.data(), ew, jam.data(), jam_by.data());
  for (int r = 0; r < n_uavs; ++r) {
    UavState& ru = ws.uavs[size_t(r)];
    ru.radar_range = float(effective_radar_range(ru, params(ru), jam[size_t(r)]));
    if (jam_by[size_t(r)] >= 0) push(EventType::Jam, jam_by[size_t(r)], r, jam[size_t(r)], true);
  }

  // Fresh pictures go to ring[t][head]; the published one is `delay` steps old.
  const int ring_size = int(ring[0].size());
  const int head = ring_head;
  std::fill(det_now.begin(), det_now.end(), 0);
  const bool broad = stride >= kBroadPhaseTeamSize;
  for (int t = 0; t < 2; ++t) {
    const int et = other_team(t);
    std::vector<Track>& pic = ring[t][size_t(head)];
    const std::vector<Track>& prev = ring[t][size_t((head + ring_size - 1) % ring_size)];
    if (&pic != &prev) std::copy(prev.begin(), prev.end(), pic.begin());
    for (Track& tr : pic) {
      tr.seen = false;
      tr.passive = false;
      tr.passive_unit = -1;
      tr.radar = 0;
    }
    for (int u = 0; u < ws.team_size[t]; ++u) {
      const int s = ws.slot(t, u);
      const UavState& me = ws.uavs[size_t(s)];
      if (!me.alive || me.radar == 0) continue;
      const double range = me.radar_range;
      auto consider = [&](int es) {
        const UavState& en = ws.uavs[size_t(es)];
        if (!en.alive) return;
        if (!radar_covers(me, range, sp.fighter_radar_cone, en.x, en.y)) return;
        if (sp.line_of_sight && has_sight) {
          SightRay ray;
          world->RayCast(&ray, {to_b2(me.x), to_b2(me.y)}, {to_b2(en.x), to_b2(en.y)});
          if (ray.blocked) return;
        }
        const int e = unit_of(es);
        det_now[size_t(s * stride + e)] = 1;
        if (!det_prev[size_t(s * stride + e)]) {
          push(EventType::Detect, s, es, 0.0f, true);
          cnt[t].detections++;
        }
        pic[size_t(e)].seen = true;
      };
      if (broad) {
        query_hits.clear();
        UavQuery q;
        q.team = et;
        q.out = &query_hits;
        q.uavs = &ws.uavs;
        const float r = to_b2(range);
        b2AABB box;
        box.lowerBound = {to_b2(me.x) - r, to_b2(me.y) - r};
        box.upperBound = {to_b2(me.x) + r, to_b2(me.y) + r};
        world->QueryAABB(&q, box);
        // Tree order depends on insertion history; sort so events are ordered
        // by slot exactly as in the all-pairs path.
        std::sort(query_hits.begin(), query_hits.end());
        for (int es : query_hits) consider(es);
      } else {
        for (int e = 0; e < ws.team_size[et]; ++e) consider(ws.slot(et, e));
      }
    }
    for (int e = 0; e < ws.team_size[et]; ++e) {
      Track& tr = pic[size_t(e)];
      const UavState& en = ws.uav(et, e);
      // Detected: true position plus noise (sensing.h); then passive receivers.
      if (tr.seen) refresh_track(tr, en, sp.position_noise, ws.step, rng);
      sense_passive(ws, t, en, ew, sp.bearing_noise, rng, tr);
    }
    const int delay = ring_size - 1;
    const std::vector<Track>& pub = ring[t][size_t((head + ring_size - delay) % ring_size)];
    std::copy(pub.begin(), pub.end(), ws.tracks[t].begin());
    for (size_t e = 0; e < pub.size(); ++e) {
      track_dir[t][2 * e] = std::cos(pub[e].heading);
      track_dir[t][2 * e + 1] = std::sin(pub[e].heading);
    }
  }
  ring_head = (ring_head + 1) % ring_size;
}

void Arena::Impl::count_inside(int in_count[2]) {
  in_count[0] = in_count[1] = 0;
  std::fill(inside.begin(), inside.end(), 0);
  if (objective < 0) return;
  for (int s = 0; s < n_uavs; ++s) {
    const UavState& u = ws.uavs[size_t(s)];
    if (!u.alive) continue;
    // The centre of the UAV must be inside the outline (a point-in-polygon test
    // after the bounding-box reject; Box2D's sensor contacts lag one step).
    if (u.x < objective_box.lo.x || u.x > objective_box.hi.x || u.y < objective_box.lo.y ||
        u.y > objective_box.hi.y)
      continue;
    if (!point_in_polygon(objective_outline, {u.x, u.y})) continue;
    inside[size_t(s)] = 1;
    in_count[u.team]++;
  }
}

void Arena::Impl::update_capture() {
  if (objective < 0) return;
  int in_count[2];
  count_inside(in_count);
  const int captured = capture.update(in_count[0], in_count[1]);
  ws.capture_holder = capture.holder();
  ws.capture_progress = float(capture.progress());
  ws.contested = capture.contested();
  ws.captured_by = capture.captured_by();
  if (captured >= 0) {
    Event e;
    e.type = EventType::Captured;
    e.team = uint8_t(captured);
    e.unit = -1;
    e.target = -1;
    e.value = 1.0f;
    ws.events.push_back(e);
  }
}

void Arena::Impl::finish_step() {
  const int alive0 = ws.alive_count(0), alive1 = ws.alive_count(1);
  if (alive0 == 0 || alive1 == 0) {
    ws.terminated = true;
    ws.end_reason = EndReason::Elimination;
    ws.winner = alive0 > 0 ? 0 : (alive1 > 0 ? 1 : -1);
  } else if (ws.captured_by >= 0) {
    ws.terminated = true;
    ws.end_reason = EndReason::Capture;
    ws.winner = ws.captured_by;
  } else if (ws.step >= sc.max_steps) {
    // A time limit, not a terminal state: learners bootstrap through it.
    ws.truncated = true;
    ws.end_reason = EndReason::TimeLimit;
    ws.winner = alive0 > alive1 ? 0 : (alive1 > alive0 ? 1 : -1);
  }
  RewardInputs in = reward_inputs();
  in.events = std::span<const Event>(ws.events);
  in.episode_end = ws.done();
  in.detected = std::span<const uint8_t>(det_prev);
  in.stride = stride;
  in.inside = std::span<const uint8_t>(inside);
  compute_rewards(sc.rewards, ws, in, std::span<float>(raw), std::span<float>(ws.reward));
  for (int s = 0; s < n_uavs; ++s) ws.episode_reward[size_t(s)] += ws.reward[size_t(s)];
  det_prev.swap(det_now);
}

void Arena::Impl::step(std::span<const UavAction> actions) {
  if (ws.done()) return;
  if (int(actions.size()) < n_uavs)
    throw std::invalid_argument("Arena::step: " + std::to_string(actions.size()) +
                                " actions for " + std::to_string(n_uavs) + " uavs");
  ws.events.clear();
  ws.step++;
  const bool ew_on = sc.ew.enabled;
  for (int s = 0; s < n_uavs; ++s) {
    UavState& u = ws.uavs[size_t(s)];
    if (!u.alive) continue;
    if (u.cooldown > 0) u.cooldown--;
    const UavAction& a = actions[size_t(s)];
    // Out-of-range discrete values mean "off" rather than an error: a policy
    // head can only produce valid values, and a bad one must not crash a run.
    u.radar = int16_t(a.radar >= 1 && a.radar <= K ? a.radar : 0);
    u.jammer = int16_t(ew_on && u.type == UavType::Fighter && a.jammer >= 1 && a.jammer <= K + 1
                           ? a.jammer : 0);
  }
  run_combat(actions);
  run_flight(actions);
  run_sensing();
  update_capture();
  finish_step();
}

// ---------------------------------------------------------------------------

Arena::Arena(const Scenario& s) : impl_(std::make_unique<Impl>(s)) { impl_->reset(0); }
Arena::~Arena() = default;
Arena::Arena(Arena&&) noexcept = default;
Arena& Arena::operator=(Arena&&) noexcept = default;

void Arena::reset(uint64_t seed) { impl_->reset(seed); }
void Arena::step(std::span<const UavAction> actions) { impl_->step(actions); }
const Scenario& Arena::scenario() const { return impl_->sc; }
const WorldState& Arena::state() const { return impl_->ws; }
int Arena::num_uavs() const { return impl_->n_uavs; }
int Arena::team_size(int team) const { return impl_->ws.team_size[team]; }
uint64_t Arena::episode_seed() const { return impl_->seed; }
Rng& Arena::rng() { return impl_->rng; }

void Arena::place_uav(int team, int unit, Vec2 pos, double heading, double speed) {
  Impl& m = *impl_;
  if (team < 0 || team > 1 || unit < 0 || unit >= m.ws.team_size[team])
    throw std::out_of_range("Arena::place_uav: no uav " + std::to_string(unit) + " on team " +
                            std::to_string(team));
  const int s = m.ws.slot(team, unit);
  UavState& u = m.ws.uavs[size_t(s)];
  u.x = float(std::clamp(pos.x, kUavRadius, m.sc.map_size.x - kUavRadius));
  u.y = float(std::clamp(pos.y, kUavRadius, m.sc.map_size.y - kUavRadius));
  u.heading = float(wrap_angle(heading));
  if (speed > 0.0) u.speed = float(speed);
  m.bodies[size_t(s)]->SetTransform({to_b2(u.x), to_b2(u.y)}, 0.0f);
  int in_count[2];
  m.count_inside(in_count);
}

const ObservationLayout& Arena::obs_layout(UavType type) const { return impl_->layouts[0][int(type)]; }
const ObservationLayout& Arena::obs_layout(int team, UavType type) const {
  return impl_->layouts[team][int(type)];
}
int Arena::obs_size(int team, int unit) const {
  return impl_->layouts[team][int(impl_->ws.uav(team, unit).type)].size;
}
void Arena::observe(int team, int unit, float* out) const {
  const auto& L = impl_->layouts[team][int(impl_->ws.uav(team, unit).type)];
  write_observation(impl_->sc, impl_->ws, L, impl_->objective_view(), team, unit, out,
                    impl_->track_dir[team].data());
}
ActionLayout Arena::action_layout(int team) const {
  ActionLayout a;
  a.continuous = 2;
  a.radar_choices = impl_->K + 1;
  a.jammer_choices = impl_->K + 2;
  a.attack_choices = impl_->ws.team_size[other_team(team)] + 1;
  return a;
}

EpisodeMetrics Arena::metrics(int team) const {
  const WorldState& ws = impl_->ws;
  const auto& c = impl_->cnt[team];
  EpisodeMetrics m;
  const int M = ws.team_size[team];
  double sum = 0;
  for (int u = 0; u < M; ++u) sum += ws.episode_reward[size_t(ws.slot(team, u))];
  m.average_reward = M > 0 ? sum / M : 0.0;  // paper 3.4
  m.preservation = M > 0 ? double(ws.alive_count(team)) / M : 0.0;  // paper 3.4
  if (ws.done()) {
    m.outcome = ws.winner == team ? Outcome::Win : (ws.winner < 0 ? Outcome::Draw : Outcome::Loss);
  }
  m.captured = ws.captured_by == team;
  m.kills = c.kills;
  m.losses = c.losses;
  m.shots = c.shots;
  m.hits = c.hits;
  m.failed_attacks = c.failed;
  m.detections = c.detections;
  m.length = ws.step;
  m.end_reason = ws.end_reason;
  return m;
}

}  // namespace skyisle::sim
