// sim/world/arena.h — one battle environment (PufferLib ocean-env shape: a small object
// with reset/step, buffers borrowed from the caller, its own RNG, no allocation
// per step). Owns the Box2D world and the WorldState.
#pragma once
#include <memory>
#include <span>

#include "sim/world/action.h"
#include "sim/world/metrics.h"
#include "sim/world/observation.h"
#include "sim/world/random.h"
#include "sim/scenario/scenario.h"
#include "sim/world/world.h"

namespace skyisle::sim {

class Arena {
 public:
  // Precondition: validate_scenario(s) is empty (throws std::invalid_argument otherwise).
  explicit Arena(const Scenario& s);
  ~Arena();
  Arena(Arena&&) noexcept;
  Arena& operator=(Arena&&) noexcept;
  Arena(const Arena&) = delete;
  Arena& operator=(const Arena&) = delete;

  // Spawns both teams (paper 4.3) with this episode's seed; clears the picture.
  void reset(uint64_t seed);
  // Advances one step. actions: one per uav slot (red 0..N-1 then blue), size
  // num_uavs(). Fills state().reward/events and the terminated/truncated flags.
  // Calling step() after done() is a no-op.
  void step(std::span<const UavAction> actions);

  const Scenario& scenario() const;
  const WorldState& state() const;
  int num_uavs() const;
  int team_size(int team) const;
  uint64_t episode_seed() const;

  const ObservationLayout& obs_layout(UavType type) const;   // red team's layout
  // Layout of `type` units on `team` (differs from red's when team sizes differ).
  const ObservationLayout& obs_layout(int team, UavType type) const;
  int obs_size(int team, int unit) const;
  // Writes obs_size(team, unit) floats for that unit, from its team's picture.
  void observe(int team, int unit, float* out) const;
  ActionLayout action_layout(int team) const;

  // Accumulated metrics of the current episode so far (final once done()).
  EpisodeMetrics metrics(int team) const;

  // Moves one UAV (editor, tests, scripted set-ups): sets its position (clamped
  // into the map), heading and, when speed > 0, its speed; its Box2D body
  // follows. The team picture updates on the next step.
  void place_uav(int team, int unit, Vec2 pos, double heading, double speed = 0.0);

  // Random generator of this arena (policies that need randomness keep their own).
  Rng& rng();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace skyisle::sim
