// sim/world/box2d_baseline.cpp — see box2d_baseline.h.
#include "sim/world/box2d_baseline.h"

#include <box2d/box2d.h>

#include <cmath>

#include "sim/world/box2d_scale.h"

namespace skyisle::sim {

Box2dBaseline::Box2dBaseline(int n, Vec2 map_size, uint64_t seed) : map_(map_size) {
  Rng rng(seed);
  world_ = std::make_unique<b2World>(b2Vec2(0.0f, 0.0f));
  world_->SetAllowSleeping(false);
  world_->SetContinuousPhysics(false);
  const float W = to_b2(map_size.x), H = to_b2(map_size.y);
  b2BodyDef wd;
  b2Body* walls = world_->CreateBody(&wd);
  const b2Vec2 c[4] = {{0, 0}, {W, 0}, {W, H}, {0, H}};
  for (int i = 0; i < 4; ++i) {
    b2EdgeShape e;
    e.SetTwoSided(c[i], c[(i + 1) % 4]);
    b2FixtureDef fd;
    fd.shape = &e;
    walls->CreateFixture(&fd);
  }
  // One sensor island: the default 160 x 100 u box at the map centre.
  b2BodyDef id;
  b2Body* island = world_->CreateBody(&id);
  b2PolygonShape box;
  box.SetAsBox(to_b2(80.0), to_b2(50.0), {W * 0.5f, H * 0.5f}, 0.0f);
  b2FixtureDef ifd;
  ifd.shape = &box;
  ifd.isSensor = true;
  island->CreateFixture(&ifd);

  b2CircleShape circle;
  circle.m_radius = to_b2(kUavRadius);
  for (int i = 0; i < n; ++i) {
    b2BodyDef bd;
    bd.type = b2_dynamicBody;
    bd.fixedRotation = true;
    bd.allowSleep = false;
    bd.position = {to_b2(20.0 + rng.uniform_double() * (map_size.x - 40.0)),
                   to_b2(20.0 + rng.uniform_double() * (map_size.y - 40.0))};
    b2Body* b = world_->CreateBody(&bd);
    b2FixtureDef fd;
    fd.shape = &circle;
    fd.density = 1.0f;
    fd.friction = 0.0f;
    fd.filter.categoryBits = 0x1;
    fd.filter.maskBits = 0xFFFE;  // no body-body contacts, as in the arena's default
    b->CreateFixture(&fd);
    bodies_.push_back(b);
    heading_.push_back(rng.uniform_double() * 2.0 * kPi);
    turn_.push_back((rng.uniform_double() * 2.0 - 1.0) * 0.26);
  }
}

Box2dBaseline::~Box2dBaseline() = default;

void Box2dBaseline::step() {
  constexpr double kSpeed = 4.0;  // u/step: mid speed of the flight model
  for (size_t i = 0; i < bodies_.size(); ++i) {
    const b2Vec2 p = bodies_[i]->GetPosition();
    double h = heading_[i] + turn_[i];
    const double x = from_b2(p.x), y = from_b2(p.y);
    // Reflect at the walls so bodies keep moving through the whole map.
    if ((x < 10.0 && std::cos(h) < 0) || (x > map_.x - 10.0 && std::cos(h) > 0)) h = kPi - h;
    if ((y < 10.0 && std::sin(h) < 0) || (y > map_.y - 10.0 && std::sin(h) > 0)) h = -h;
    heading_[i] = wrap_angle(h);
    bodies_[i]->SetLinearVelocity({to_b2(kSpeed * std::cos(h)), to_b2(kSpeed * std::sin(h))});
  }
  world_->Step(kBox2dTimeStep, 1, 1);
}

}  // namespace skyisle::sim
