// app/ui/replay_viewer.h — the replay viewer: open a .skyrep, play /
// pause / speed / step, a timeline scrubber with kill and capture markers, a unit
// inspector (state, reward so far), an event log, and export of the current
// frame or a range to PNG / video. The arena is the render module's scene
// (render::SceneBuilder) drawn into ImGui's draw list.
#pragma once
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "app/ui/layout.h"
#include "sim/recording/recording.h"

namespace skyisle::render {
class SceneBuilder;
class FontAtlas;
class GlRenderer;
struct DrawList;
}  // namespace skyisle::render

namespace skyisle::app::ui {

class ReplayViewer {
 public:
  ReplayViewer();
  ~ReplayViewer();

  std::string path_input;        // the Replay path field
  std::string export_dir = "replay_export";
  int export_from = 0, export_to = 0;

  // Loads `file`; on failure (missing, truncated, corrupted) the error is shown
  // and whatever was open stays open.
  bool open(const std::string& file);
  bool loaded() const { return replay_.has_value(); }
  const sim::Recording* replay() const { return replay_ ? &*replay_ : nullptr; }
  int frame() const { return frame_; }
  void seek(int frame);
  void set_playing(bool p) { playing_ = p; }
  bool playing() const { return playing_; }

  const std::string& status() const { return status_; }
  bool status_is_error() const { return status_is_error_; }

  // Draws the viewer windows; advances playback by one UI frame.
  void draw(const Layout& layout);
  // Renders the current frame off-screen with render::GlRenderer (own context)
  // and writes PNGs / a video; the caller re-binds its context afterwards.
  bool export_range(int from, int to, const std::string& out, std::string* error);

  // Cumulative reward of uav slot `u` up to and including `frame`.
  double reward_so_far(int frame, int u) const;

 private:
  std::optional<sim::Recording> replay_;
  std::string path_;
  int frame_ = 0;
  bool playing_ = false;
  float speed_ = 1.0f;           // replay frames per UI frame
  double accum_ = 0.0;
  int selected_unit_ = 0;
  std::string status_;
  bool status_is_error_ = false;
  std::vector<double> cum_reward_;   // [frame * n_uav + u]
  std::vector<int> kill_frames_, capture_frames_;
  std::unique_ptr<render::FontAtlas> font_;
  std::unique_ptr<render::SceneBuilder> scene_;
  std::unique_ptr<render::DrawList> list_;
  unsigned int font_texture_ = 0;   // GL texture of the render font, for ImGui
  void draw_scene(ImDrawList* dl, ImVec2 at, ImVec2 size);
  void draw_timeline();
  void draw_units();
  void draw_events();
};

}  // namespace skyisle::app::ui
