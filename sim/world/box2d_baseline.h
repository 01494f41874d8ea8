// sim/world/box2d_baseline.h — the bare Box2D reference the env step is compared with
// (README "Performance": env step <= ~2 x this): a b2World at the arena's scale and settings
// (box2d_scale.h; zero gravity, no sleeping, no TOI, 1 velocity + 1 position
// iteration) with `bodies` moving circle bodies, one sensor island and the
// four map walls. Each step sets every body's velocity (a constant-rate turn,
// reflected at the walls) and calls b2World::Step — the floor any env step pays.
#pragma once
#include <memory>
#include <vector>

#include "sim/world/random.h"
#include "sim/world/types.h"

class b2World;
class b2Body;

namespace skyisle::sim {

class Box2dBaseline {
 public:
  Box2dBaseline(int bodies, Vec2 map_size, uint64_t seed);
  ~Box2dBaseline();
  Box2dBaseline(const Box2dBaseline&) = delete;
  Box2dBaseline& operator=(const Box2dBaseline&) = delete;
  void step();
  int bodies() const { return int(bodies_.size()); }

 private:
  std::unique_ptr<b2World> world_;
  std::vector<b2Body*> bodies_;
  std::vector<double> heading_, turn_;
  Vec2 map_;
};

}  // namespace skyisle::sim
