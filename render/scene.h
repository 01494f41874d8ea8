// render/scene.h — the scene builder (MuJoCo's two-stage rendering, stage one):
// scenario + one world state + camera -> a DrawList of pixel-space triangles.
// No GL here (the GLU tessellator is a CPU algorithm; we give it our own
// callbacks), so this is testable without a context and shared by the replay
// renderer, the `render` command and the ImGui viewer.
#pragma once
#include <span>
#include <vector>

#include "render/camera.h"
#include "render/draw_list.h"
#include "render/palette.h"
#include "render/reward_tally.h"
#include "render/text.h"
#include "sim/recording/recording.h"
#include "sim/scenario/scenario.h"
#include "sim/world/world.h"

namespace skyisle::render {

// A read-only view of one state, from a live WorldState or a RecordingFrame.
struct FrameView {
  int step = 0;
  int team_size[2] = {0, 0};
  std::span<const sim::UavState> uavs;
  std::span<const sim::Track> tracks[2];  // may be empty (links then use range only)
  std::span<const sim::Event> events;     // events of the step that produced this state
  int capture_holder = -1;
  float capture_progress = 0;
  bool contested = false;
  int captured_by = -1;
  double score[2] = {0, 0};               // sum of each side's rewards so far, as recorded
                                          // (with the `mission` profile's shaping when it is on)
  std::span<const float> rewards;         // per uav, received arriving at this state
  bool done = false;
  int winner = -1;                        // when done: -1 draw
  sim::EndReason end_reason = sim::EndReason::None;

  const sim::UavState* uav(int team, int unit) const {
    if (team < 0 || team > 1 || unit < 0 || unit >= team_size[team]) return nullptr;
    size_t i = size_t(team == 0 ? unit : team_size[0] + unit);
    return i < uavs.size() ? &uavs[i] : nullptr;
  }
};

FrameView view_of(const sim::WorldState& w);
// `score` is the running sum of rewards up to this frame (the replay renderer keeps it).
FrameView view_of(const sim::RecordingFrame& f, const int team_size[2], const double score[2]);

// Alive units of each side whose centre is inside the objective island — the
// counts the capture rule reads (sim/world/capture.h, the arena's inside test).
struct IslandPresence {
  bool has_objective = false;
  int inside[2] = {0, 0};
};

// The two HUD rows as text (the builder draws them; tests read them).
struct HudText {
  char step[32] = "";
  char side[2][96] = {"", ""};   // "RED 5/5  reward +12.0  shaped +3.1"
  char island[64] = "";          // "island: RED 3 inside, BLUE 0"
  char status[64] = "";          // "held by RED 45%", "captured by RED", "contested 40%"...
  char result[64] = "";          // "RED wins (capture)" on the last frame, else ""
  int status_team = -1;          // colour of the status text and gauge (-1: neutral)
  float gauge = -1;              // capture progress drawn as a bar, 0..1; < 0: no gauge
};

class SceneBuilder {
 public:
  // Tessellates every island once (concave outlines through the GLU tessellator).
  // `font` must outlive the builder.
  SceneBuilder(const sim::Scenario& scenario, const Palette& palette, const FontAtlas& font);

  // Feeds the trail history and the HUD's reward sums. Consecutive steps extend
  // the trails; any jump (seek, new episode) restarts them at the current
  // positions. The sums without shaping (render/reward_tally.h) are known for
  // states followed one by one from step 0; after a seek the HUD shows the
  // recorded ("shaped") sums only.
  void observe(const FrameView& frame);
  void clear_trails();

  // Builds the whole frame into `out` (cleared first, capacity kept).
  void build(const FrameView& frame, const Camera& camera, DrawList& out) const;

  // Unit labels ("F3", "R1": type letter + unit index in the side), off by default.
  void set_labels(bool on) { labels_ = on; }
  bool labels() const { return labels_; }

  IslandPresence presence(const FrameView& frame) const;
  HudText hud_text(const FrameView& frame) const;
  // The scenario's rewards carry potential-based shaping (profile `mission`,
  // sim/world/rewards.h), so recorded rewards differ from the reward table's.
  bool shaping() const;

  // Cameras that leave room for the HUD strip at the top.
  Camera default_camera(int width, int height) const;
  Camera region_camera(const Region& region, int width, int height) const;
  float ui_scale(int height) const;
  float hud_height(int height) const { return palette_.hud_height * ui_scale(height); }

  const Palette& palette() const { return palette_; }
  const sim::Scenario& scenario() const { return scenario_; }
  // Island fill triangles in map units (3 vertices each), for tests.
  const std::vector<sim::Vec2>& island_triangles(size_t i) const { return islands_[i].triangles; }
  const std::vector<sim::Vec2>& island_outline(size_t i) const { return islands_[i].outline; }

 private:
  // build()'s passes, back to front (scene.cpp).
  struct BuildPass;
  void draw_map(BuildPass& pass) const;
  void draw_islands(BuildPass& pass) const;
  void draw_sensors(BuildPass& pass) const;
  void draw_trails(BuildPass& pass) const;
  void draw_detections(BuildPass& pass) const;
  void draw_events(BuildPass& pass) const;
  void draw_wrecks(BuildPass& pass) const;
  void draw_uavs(BuildPass& pass) const;
  void draw_labels(BuildPass& pass) const;
  void draw_hud(BuildPass& pass) const;
  struct IslandMesh {
    std::vector<sim::Vec2> outline;
    std::vector<sim::Vec2> triangles;
    sim::Vec2 centroid;
    double radius = 0;  // max distance of the outline from the centroid (capture ring)
    bool objective = false;
  };
  sim::Scenario scenario_;
  Palette palette_;
  const FontAtlas* font_;
  std::vector<IslandMesh> islands_;
  RewardTally tally_;
  int objective_ = -1;              // index into islands_, -1 when none
  bool labels_ = false;
  int trail_len_ = 0;
  int last_step_ = -1;
  size_t trail_uavs_ = 0;
  std::vector<sim::Vec2> trail_;   // [uav * trail_len_ + k], ring buffer
  std::vector<int> trail_count_;   // valid entries per uav
  std::vector<int> trail_head_;    // next write index per uav
};

// Triangulates a simple polygon (CCW or CW, convex or concave) with the GLU
// tessellator; returns 3 vertices per triangle. Throws std::runtime_error when
// GLU reports an error.
std::vector<sim::Vec2> tessellate_polygon(const std::vector<sim::Vec2>& outline);

}  // namespace skyisle::render
