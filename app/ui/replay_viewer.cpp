// app/ui/replay_viewer.cpp — see replay_viewer.h.
#include "app/ui/replay_viewer.h"

#define GL_GLEXT_PROTOTYPES
#include <GL/gl.h>
#include <imgui_internal.h>

#include <algorithm>
#include <cstdio>

#include "app/ui/widget_registry.h"
#include "render/camera.h"
#include "render/draw_list.h"
#include "render/replay_renderer.h"
#include "render/scene.h"
#include "render/text.h"

namespace skyisle::app::ui {
namespace {

const ImVec4 kErrorColour(1.0f, 0.42f, 0.38f, 1.0f);
constexpr ImU32 kKillMarker = IM_COL32(235, 80, 70, 255);
constexpr ImU32 kCaptureMarker = IM_COL32(255, 210, 60, 255);

}  // namespace

ReplayViewer::ReplayViewer() = default;

ReplayViewer::~ReplayViewer() {
  if (font_texture_) glDeleteTextures(1, &font_texture_);
}

bool ReplayViewer::open(const std::string& file) {
  if (file.empty()) {
    status_ = "open: type a .skyrep path in the Replay field first";
    status_is_error_ = true;
    return false;
  }
  sim::Recording r;
  try {
    r = sim::read_recording(file);
  } catch (const std::exception& e) {
    status_ = std::string("cannot open replay: ") + e.what();
    status_is_error_ = true;
    return false;
  }
  if (r.frames.empty()) {
    status_ = "cannot open replay: " + file + ": no frames";
    status_is_error_ = true;
    return false;
  }
  if (!font_) font_ = std::make_unique<render::FontAtlas>();
  if (!list_) list_ = std::make_unique<render::DrawList>();
  scene_ = std::make_unique<render::SceneBuilder>(r.header.scenario, render::default_palette(), *font_);
  // Prefix sums of rewards so the unit inspector's "reward so far" is O(1).
  const size_t n = r.frames.front().uavs.size();
  cum_reward_.assign(r.frames.size() * n, 0.0);
  kill_frames_.clear();
  capture_frames_.clear();
  for (size_t f = 0; f < r.frames.size(); ++f) {
    for (size_t u = 0; u < n; ++u) {
      const double prev = f > 0 ? cum_reward_[(f - 1) * n + u] : 0.0;
      const double add = u < r.frames[f].rewards.size() ? double(r.frames[f].rewards[u]) : 0.0;
      cum_reward_[f * n + u] = prev + add;
    }
    for (const sim::Event& e : r.frames[f].events) {
      if (e.type == sim::EventType::Kill) kill_frames_.push_back(int(f));
      if (e.type == sim::EventType::Captured) capture_frames_.push_back(int(f));
    }
  }
  replay_ = std::move(r);
  path_ = file;
  path_input = file;
  frame_ = 0;
  playing_ = false;
  accum_ = 0;
  selected_unit_ = 0;
  export_from = 0;
  export_to = int(replay_->frames.size()) - 1;
  status_ = "opened " + file + " (" + std::to_string(replay_->frames.size()) + " frames)";
  status_is_error_ = false;
  return true;
}

void ReplayViewer::seek(int frame) {
  if (!replay_) return;
  frame_ = std::clamp(frame, 0, int(replay_->frames.size()) - 1);
}

double ReplayViewer::reward_so_far(int frame, int u) const {
  if (!replay_) return 0.0;
  const size_t n = replay_->frames.front().uavs.size();
  if (frame < 0 || size_t(frame) >= replay_->frames.size() || u < 0 || size_t(u) >= n) return 0.0;
  return cum_reward_[size_t(frame) * n + size_t(u)];
}

bool ReplayViewer::export_range(int from, int to, const std::string& out, std::string* error) {
  if (!replay_) {
    if (error) *error = "export: no replay is open";
    return false;
  }
  render::RenderOptions opt;
  opt.from = from;
  opt.to = to;
  const bool video = out.size() > 4 && (out.ends_with(".mp4") || out.ends_with(".gif"));
  if (video) opt.video_path = out;
  else opt.frames_dir = out;
  try {
    const render::RenderReport rep = render::render_replay_to_frames(*replay_, opt);
    status_ = "exported " + std::to_string(video ? rep.video_frames : rep.pngs) + " frame(s) to " + out;
    status_is_error_ = false;
    return true;
  } catch (const std::exception& e) {
    status_ = std::string("export failed: ") + e.what();
    status_is_error_ = true;
    if (error) *error = status_;
    return false;
  }
}

void ReplayViewer::draw_scene(ImDrawList* dl, ImVec2 at, ImVec2 size) {
  const sim::Recording& r = *replay_;
  const sim::RecordingFrame& f = r.frames[size_t(frame_)];
  const size_t n = f.uavs.size();
  double score[2] = {0, 0};
  for (size_t u = 0; u < n; ++u) score[u < size_t(r.header.team_size[0]) ? 0 : 1] += reward_so_far(frame_, int(u));
  render::FrameView view = render::view_of(f, r.header.team_size, score);
  if (size_t(frame_) + 1 == r.frames.size()) {
    view.done = true;
    view.winner = r.metrics[0].outcome == sim::Outcome::Win ? 0 : r.metrics[1].outcome == sim::Outcome::Win ? 1 : -1;
    view.end_reason = r.metrics[0].end_reason;
  }
  scene_->observe(view);
  const int w = std::max(16, int(size.x)), h = std::max(16, int(size.y));
  scene_->build(view, scene_->default_camera(w, h), *list_);

  // The atlas as an RGBA texture: white with the glyph coverage as alpha, which
  // is what ImGui's shader (colour * texture) needs.
  if (!font_texture_) {
    std::vector<uint8_t> rgba(font_->pixels().size() * 4, 255);
    for (size_t i = 0; i < font_->pixels().size(); ++i) rgba[i * 4 + 3] = font_->pixels()[i];
    glGenTextures(1, &font_texture_);
    glBindTexture(GL_TEXTURE_2D, font_texture_);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    glPixelStorei(GL_UNPACK_ROW_LENGTH, 0);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA, render::FontAtlas::kAtlasWidth, render::FontAtlas::kAtlasHeight, 0,
                 GL_RGBA, GL_UNSIGNED_BYTE, rgba.data());
  }
  // Background, then the triangles in painter's order, switching texture between
  // flat runs (ImGui's white pixel) and glyph runs (the render font).
  const render::Rgba bg = list_->clear;
  dl->AddRectFilled(at, ImVec2(at.x + float(w), at.y + float(h)), IM_COL32(bg.r, bg.g, bg.b, 255));
  const ImVec2 white = dl->_Data->TexUvWhitePixel;
  const ImTextureID font_tex = reinterpret_cast<ImTextureID>(static_cast<intptr_t>(font_texture_));
  const std::vector<render::Vertex>& v = list_->vertices;
  size_t i = 0;
  while (i + 2 < v.size()) {
    const bool textured = v[i].u >= 0;
    size_t j = i;
    while (j + 2 < v.size() && (v[j].u >= 0) == textured && j - i < 30000) j += 3;
    if (textured) dl->PushTextureID(font_tex);
    const int count = int(j - i);
    dl->PrimReserve(count, count);
    for (size_t k = i; k < j; ++k) {
      const ImVec2 uv = textured ? ImVec2(v[k].u, v[k].v) : white;
      dl->PrimWriteVtx(ImVec2(at.x + v[k].x, at.y + v[k].y), uv, v[k].rgba);
      dl->PrimWriteIdx(ImDrawIdx(dl->_VtxCurrentIdx - 1));
    }
    if (textured) dl->PopTextureID();
    i = j;
  }
}

void ReplayViewer::draw_timeline() {
  const int last = int(replay_->frames.size()) - 1;
  if (ui_button(playing_ ? "Pause" : "Play")) playing_ = !playing_;
  ImGui::SameLine();
  if (ui_button("Step back")) seek(frame_ - 1);
  ImGui::SameLine();
  if (ui_button("Step")) seek(frame_ + 1);
  ImGui::SameLine();
  ImGui::SetNextItemWidth(140);
  ImGui::SliderFloat("speed", &speed_, 0.25f, 16.0f, "%.2fx", ImGuiSliderFlags_Logarithmic);
  track_item("speed", WidgetKind::Input);
  ImGui::SameLine();
  ImGui::Text("frame %d / %d   step %d", frame_, last, replay_->frames[size_t(frame_)].step);
  ImGui::SetNextItemWidth(-1);
  int f = frame_;
  if (ImGui::SliderInt("##timeline", &f, 0, last)) seek(f);
  track_item("Timeline", WidgetKind::Input, std::to_string(frame_));
  // Event markers under the scrubber: kills red, captures gold.
  const ImVec2 a = ImGui::GetItemRectMin(), b = ImGui::GetItemRectMax();
  ImDrawList* dl = ImGui::GetWindowDrawList();
  const float pad = 6.0f, w = b.x - a.x - 2 * pad;
  auto x_of = [&](int fr) { return a.x + pad + (last > 0 ? w * float(fr) / float(last) : 0.0f); };
  ImGui::Dummy(ImVec2(b.x - a.x, 10));
  const float y0 = b.y + 2, y1 = b.y + 10;
  for (int k : kill_frames_) dl->AddLine(ImVec2(x_of(k), y0), ImVec2(x_of(k), y1), kKillMarker, 2.0f);
  for (int k : capture_frames_) dl->AddTriangleFilled(ImVec2(x_of(k), y0), ImVec2(x_of(k) - 4, y1), ImVec2(x_of(k) + 4, y1), kCaptureMarker);
  ImGui::TextDisabled("markers: %d kills (red), %d captures (gold)", int(kill_frames_.size()), int(capture_frames_.size()));
}

void ReplayViewer::draw_units() {
  const sim::RecordingFrame& f = replay_->frames[size_t(frame_)];
  const int n0 = replay_->header.team_size[0];
  if (ImGui::BeginTable("units", 7, ImGuiTableFlags_RowBg | ImGuiTableFlags_ScrollY | ImGuiTableFlags_SizingStretchProp,
                        ImVec2(0, 260))) {
    ImGui::TableSetupScrollFreeze(0, 1);
    for (const char* c : {"unit", "type", "hp", "pos", "hdg", "msl", "reward"}) ImGui::TableSetupColumn(c);
    ImGui::TableHeadersRow();
    for (size_t u = 0; u < f.uavs.size(); ++u) {
      const sim::UavState& s = f.uavs[u];
      const int team = int(u) < n0 ? 0 : 1, slot = team == 0 ? int(u) : int(u) - n0;
      ImGui::TableNextRow();
      ImGui::TableNextColumn();
      char label[32];
      std::snprintf(label, sizeof label, "%s %d", sim::team_name(team), slot);
      if (ImGui::Selectable(label, selected_unit_ == int(u), ImGuiSelectableFlags_SpanAllColumns)) selected_unit_ = int(u);
      track_item(label, WidgetKind::Selectable);
      ImGui::TableNextColumn();
      ImGui::TextUnformatted(s.type == sim::UavType::Recon ? "recon" : "fighter");
      ImGui::TableNextColumn();
      if (s.alive) ImGui::Text("%.0f", double(s.hp));
      else ImGui::TextColored(kErrorColour, "down@%d", int(s.death_step));
      ImGui::TableNextColumn();
      ImGui::Text("%.0f,%.0f", double(s.x), double(s.y));
      ImGui::TableNextColumn();
      ImGui::Text("%.0f", sim::rad_to_deg(double(s.heading)));
      ImGui::TableNextColumn();
      ImGui::Text("%d", int(s.missiles));
      ImGui::TableNextColumn();
      ImGui::Text("%+.1f", reward_so_far(frame_, int(u)));
    }
    ImGui::EndTable();
  }
  if (selected_unit_ >= 0 && size_t(selected_unit_) < f.uavs.size()) {
    const sim::UavState& s = f.uavs[size_t(selected_unit_)];
    ui_text("Unit detail",
            std::string("selected: ") + (selected_unit_ < n0 ? "red " : "blue ") +
                std::to_string(selected_unit_ < n0 ? selected_unit_ : selected_unit_ - n0) +
                (s.alive ? "  alive" : "  destroyed") + "  speed " + std::to_string(int(s.speed + 0.5f)) +
                "  radar f" + std::to_string(s.radar) + "  jammer " + std::to_string(s.jammer) +
                "  reward so far " + std::to_string(reward_so_far(frame_, selected_unit_)).substr(0, 7));
  }
}

void ReplayViewer::draw_events() {
  ImGui::BeginChild("event log");
  // The newest first, up to the current frame; detections are frequent, so only
  // combat, capture and crash events are listed.
  int shown = 0;
  for (int fr = frame_; fr >= 0 && shown < 200; --fr)
    for (const sim::Event& e : replay_->frames[size_t(fr)].events) {
      if (e.type == sim::EventType::Detect || e.type == sim::EventType::Jam) continue;
      ImGui::Text("step %5d  %-5s %2d  %-14s %s", replay_->frames[size_t(fr)].step, sim::team_name(e.team),
                  int(e.unit), sim::event_name(e.type),
                  e.target >= 0 ? ("-> " + std::to_string(e.target)).c_str() : "");
      ++shown;
    }
  if (shown == 0) ImGui::TextDisabled("no combat events yet");
  ImGui::EndChild();
}

void ReplayViewer::draw(const Layout& layout) {
  // Left: file and export. Centre: the arena. Bottom: timeline. Right: units, events.
  place_window({layout.left_top.pos, ImVec2(layout.left_top.size.x, layout.left_top.size.y + layout.left_bottom.size.y)});
  ImGui::Begin("Replay file", nullptr, kPanelFlags);
  ui_path_field("Replay path (.skyrep)", "##replay path", "Replay path", &path_input);
  if (ui_button("Open replay")) open(path_input);
  if (!status_.empty()) {
    ImGui::PushTextWrapPos(0);
    ui_text("Replay status", status_, status_is_error_ ? kErrorColour : ImVec4(0.7f, 0.75f, 0.8f, 1.0f));
    ImGui::PopTextWrapPos();
  }
  if (replay_) {
    ImGui::Separator();
    const sim::RecordingHeader& h = replay_->header;
    ImGui::Text("scenario: %s", h.scenario.name.c_str());
    ImGui::Text("seed %llu   %d v %d", static_cast<unsigned long long>(h.seed), h.team_size[0], h.team_size[1]);
    ImGui::Text("red: %s   blue: %s", h.red_policy.c_str(), h.blue_policy.c_str());
    ImGui::Text("red avg reward %.2f  preservation %.2f", replay_->metrics[0].average_reward, replay_->metrics[0].preservation);
    ImGui::Text("blue avg reward %.2f  preservation %.2f", replay_->metrics[1].average_reward, replay_->metrics[1].preservation);
    ImGui::Separator();
    ImGui::TextUnformatted("Export (PNG folder, or .mp4/.gif)");
    ImGui::SetNextItemWidth(-1);
    ui_input_text("##export path", &export_dir);
    track_item("Export path", WidgetKind::Input, export_dir);
    ImGui::SetNextItemWidth(100);
    ui_input_int("from", &export_from);
    ImGui::SameLine();
    ImGui::SetNextItemWidth(100);
    ui_input_int("to", &export_to);
    if (ui_button("Export frame")) export_range(frame_, frame_, export_dir, nullptr);
    ImGui::SameLine();
    if (ui_button("Export range")) export_range(export_from, export_to, export_dir, nullptr);
  }
  ImGui::End();

  place_window(layout.viewport);
  ImGui::Begin("Replay", nullptr, kPanelFlags | ImGuiWindowFlags_NoScrollbar);
  if (replay_) {
    if (playing_) {
      accum_ += double(speed_);
      const int adv = int(accum_);
      accum_ -= adv;
      seek(frame_ + adv);
      if (frame_ + 1 >= int(replay_->frames.size())) playing_ = false;
    }
    const ImVec2 at = ImGui::GetCursorScreenPos(), avail = ImGui::GetContentRegionAvail();
    draw_scene(ImGui::GetWindowDrawList(), at, avail);
    ImGui::Dummy(avail);
  } else {
    ImGui::TextDisabled("no replay open: type its path on the left and press Open replay");
  }
  ImGui::End();

  place_window(layout.bottom);
  ImGui::Begin("Timeline", nullptr, kPanelFlags);
  if (replay_) draw_timeline();
  ImGui::End();

  place_window(layout.right);
  ImGui::Begin("Units", nullptr, kPanelFlags);
  if (replay_) {
    draw_units();
    ImGui::Separator();
    ImGui::TextUnformatted("Event log");
    draw_events();
  }
  ImGui::End();
}

}  // namespace skyisle::app::ui
