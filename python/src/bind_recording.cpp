// python/src/bind_recording.cpp — .skyrep replays (sim/recording.h) as numpy arrays:
// one (frames, uavs) array per UAV field, (frames, enemies) per track field and
// team, the actions as ACTION_DTYPE, the events as flat columns with their frame.
#include <pybind11/stl.h>

#include <memory>
#include <string>
#include <vector>

#include "python/src/bindings.h"
#include "python/src/convert.h"
#include "sim/recording.h"

namespace skyisle::py {
namespace {

// Shares one parsed replay between the reader and verify()/render_frame.
struct RecordingHandle {
  std::shared_ptr<sim::Recording> replay;
};

template <class T, class F>
pyb::array_t<T> column(const sim::Recording& r, size_t width, F&& get) {
  const size_t F_ = r.frames.size();
  pyb::array_t<T> out({pyb::ssize_t(F_), pyb::ssize_t(width)});
  T* o = out.mutable_data();
  for (size_t f = 0; f < F_; ++f)
    for (size_t i = 0; i < width; ++i) o[f * width + i] = get(r.frames[f], i);
  return out;
}

pyb::dict recording_arrays(const sim::Recording& r) {
  pyb::dict d;
  const sim::RecordingHeader& h = r.header;
  pyb::dict hd;
  hd["format_version"] = h.format_version;
  hd["skyisle_version"] = h.skyisle_version;
  hd["seed"] = h.seed;
  hd["red_policy"] = h.red_policy;
  hd["blue_policy"] = h.blue_policy;
  hd["team_size"] = pyb::make_tuple(h.team_size[0], h.team_size[1]);
  hd["scenario_json"] = h.scenario_json;
  d["header"] = hd;
  d["terminated"] = r.terminated;
  d["truncated"] = r.truncated;
  d["metrics"] = pyb::dict(pyb::arg("red") = metrics_dict(r.metrics[0]), pyb::arg("blue") = metrics_dict(r.metrics[1]));
  const size_t U = size_t(h.team_size[0] + h.team_size[1]);
  for (const sim::RecordingFrame& f : r.frames)
    if (f.uavs.size() != U) throw pyb::value_error("replay frame " + std::to_string(f.step) + ": uav count differs from the header");
  const size_t F = r.frames.size();
  {
    auto steps = pyb::array_t<int32_t>(pyb::ssize_t(F));
    for (size_t f = 0; f < F; ++f) steps.mutable_data()[f] = r.frames[f].step;
    d["step"] = steps;
  }
  pyb::dict u;
  using Fr = sim::RecordingFrame;
#define SKYISLE_UAV_COL(T, name, expr) u[name] = column<T>(r, U, [](const Fr& f, size_t i) { return T(f.uavs[i].expr); })
  SKYISLE_UAV_COL(float, "x", x);
  SKYISLE_UAV_COL(float, "y", y);
  SKYISLE_UAV_COL(float, "heading", heading);
  SKYISLE_UAV_COL(float, "roll", roll);
  SKYISLE_UAV_COL(float, "speed", speed);
  SKYISLE_UAV_COL(float, "hp", hp);
  SKYISLE_UAV_COL(uint8_t, "type", type);
  SKYISLE_UAV_COL(uint8_t, "team", team);
  SKYISLE_UAV_COL(bool, "alive", alive);
  SKYISLE_UAV_COL(int16_t, "missiles", missiles);
  SKYISLE_UAV_COL(int16_t, "cooldown", cooldown);
  SKYISLE_UAV_COL(int16_t, "radar", radar);
  SKYISLE_UAV_COL(int16_t, "jammer", jammer);
  SKYISLE_UAV_COL(float, "radar_range", radar_range);
  SKYISLE_UAV_COL(int16_t, "death_step", death_step);
#undef SKYISLE_UAV_COL
  d["uavs"] = u;
  pyb::dict tracks;
  for (int t = 0; t < 2; ++t) {
    const size_t T = size_t(h.team_size[1 - t]);
    for (const sim::RecordingFrame& f : r.frames)
      if (f.tracks[t].size() != T) throw pyb::value_error("replay frame " + std::to_string(f.step) + ": track count differs from the header");
    pyb::dict k;
#define SKYISLE_TRACK_COL(Ty, name, expr) \
  k[name] = column<Ty>(r, T, [t](const Fr& f, size_t i) { return Ty(f.tracks[t][i].expr); })
    SKYISLE_TRACK_COL(bool, "seen", seen);
    SKYISLE_TRACK_COL(float, "x", x);
    SKYISLE_TRACK_COL(float, "y", y);
    SKYISLE_TRACK_COL(float, "heading", heading);
    SKYISLE_TRACK_COL(int16_t, "radar", radar);
    SKYISLE_TRACK_COL(int16_t, "last_seen_step", last_seen_step);
    SKYISLE_TRACK_COL(bool, "passive", passive);
    SKYISLE_TRACK_COL(float, "passive_bearing", passive_bearing);
    SKYISLE_TRACK_COL(int16_t, "passive_unit", passive_unit);
#undef SKYISLE_TRACK_COL
    tracks[sim::team_name(t)] = k;
  }
  d["tracks"] = tracks;
  // Actions that lead from frame f to f+1 (the last frame has none: zeros, has_actions false).
  pyb::array actions(action_dtype(), {pyb::ssize_t(F), pyb::ssize_t(U)});
  auto has_actions = pyb::array_t<bool>(pyb::ssize_t(F));
  auto* a = static_cast<sim::UavAction*>(actions.mutable_data());
  pyb::array_t<float> rewards({pyb::ssize_t(F), pyb::ssize_t(U)});
  auto has_rewards = pyb::array_t<bool>(pyb::ssize_t(F));
  for (size_t f = 0; f < F; ++f) {
    const Fr& fr = r.frames[f];
    has_actions.mutable_data()[f] = fr.actions.size() == U;
    has_rewards.mutable_data()[f] = fr.rewards.size() == U;
    for (size_t i = 0; i < U; ++i) {
      a[f * U + i] = fr.actions.size() == U ? fr.actions[i] : sim::UavAction{};
      rewards.mutable_data()[f * U + i] = fr.rewards.size() == U ? fr.rewards[i] : 0.0f;
    }
  }
  d["actions"] = actions;
  d["has_actions"] = has_actions;
  d["rewards"] = rewards;
  d["has_rewards"] = has_rewards;
  std::vector<int32_t> ef;
  std::vector<std::string> et;
  std::vector<uint8_t> eteam;
  std::vector<int16_t> eu, etg;
  std::vector<float> ev;
  for (size_t f = 0; f < F; ++f)
    for (const sim::Event& e : r.frames[f].events) {
      ef.push_back(int32_t(f));
      et.push_back(sim::event_name(e.type));
      eteam.push_back(e.team);
      eu.push_back(e.unit);
      etg.push_back(e.target);
      ev.push_back(e.value);
    }
  pyb::dict ed;
  ed["frame"] = pyb::array_t<int32_t>(pyb::ssize_t(ef.size()), ef.data());
  ed["type"] = et;
  ed["team"] = pyb::array_t<uint8_t>(pyb::ssize_t(eteam.size()), eteam.data());
  ed["unit"] = pyb::array_t<int16_t>(pyb::ssize_t(eu.size()), eu.data());
  ed["target"] = pyb::array_t<int16_t>(pyb::ssize_t(etg.size()), etg.data());
  ed["value"] = pyb::array_t<float>(pyb::ssize_t(ev.size()), ev.data());
  d["events"] = ed;
  pyb::dict cap;
  cap["holder"] = column<int8_t>(r, 1, [](const Fr& f, size_t) { return int8_t(f.capture_holder); });
  cap["progress"] = column<float>(r, 1, [](const Fr& f, size_t) { return f.capture_progress; });
  cap["contested"] = column<bool>(r, 1, [](const Fr& f, size_t) { return f.contested; });
  cap["captured_by"] = column<int8_t>(r, 1, [](const Fr& f, size_t) { return int8_t(f.captured_by); });
  d["capture"] = cap;
  return d;
}

}  // namespace

// Used by bind_render.cpp.
std::shared_ptr<sim::Recording> recording_of(const pyb::object& handle) { return handle.cast<RecordingHandle&>().replay; }

void bind_recording(pybind11::module_& m) {
  pyb::class_<RecordingHandle>(m, "RecordingHandle")
      .def("arrays", [](const RecordingHandle& h) { return recording_arrays(*h.replay); })
      .def("verify",
           [](const RecordingHandle& h) {
             pyb::gil_scoped_release nogil;
             return sim::verify_recording(*h.replay);
           })
      .def("to_json", [](const RecordingHandle& h) { return sim::recording_to_json(*h.replay); })
      .def("to_csv", [](const RecordingHandle& h) { return sim::recording_to_csv(*h.replay); })
      .def_property_readonly("num_frames", [](const RecordingHandle& h) { return h.replay->frames.size(); });
  m.def("read_recording",
        [](const std::string& path) {
          auto r = std::make_shared<sim::Recording>();
          {
            pyb::gil_scoped_release nogil;
            *r = sim::read_recording(path);
          }
          return RecordingHandle{r};
        },
        pyb::arg("path"));
}

}  // namespace skyisle::py
