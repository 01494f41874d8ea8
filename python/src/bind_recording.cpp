// python/src/bind_recording.cpp — .skyrep recordings (sim/recording/recording.h) as numpy
// arrays: one (frames, uavs) array per UAV field, (frames, enemies) per track field
// and team, the actions as ACTION_DTYPE, the events as flat columns with their
// frame. The columns are the rows of sim/recording/recording_fields.h, in row order.
#include <pybind11/stl.h>

#include <memory>
#include <span>
#include <string>
#include <type_traits>
#include <vector>

#include "python/src/bindings.h"
#include "python/src/convert.h"
#include "sim/recording/recording.h"
#include "sim/recording/recording_fields.h"

namespace skyisle::py {
namespace {

// Shares one parsed recording between the reader and verify()/render_frame.
struct RecordingHandle {
  std::shared_ptr<sim::Recording> recording;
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

// A field's wire value as the numpy element type of its column.
template <class T>
T element(sim::WireValue v) {
  if constexpr (std::is_same_v<T, float>) return v.f;
  else return T(v.i);
}

// Calls make(T{}) with T the numpy element type of field `f`: bool for flags,
// else the field's binary type.
template <class S, class M>
pyb::object with_element_type(const sim::RecordingField<S>& f, M&& make) {
  if (f.text == sim::Text::Flag) return make(bool{});
  switch (f.wire) {
    case sim::Wire::U8: return make(uint8_t{});
    case sim::Wire::I8: return make(int8_t{});
    case sim::Wire::I16: return make(int16_t{});
    case sim::Wire::F32: return make(float{});
  }
  return pyb::none();
}

// One (frames, width) column per row; `item(frame, i)` is the i-th item of a frame.
template <class S, class Item>
pyb::dict columns(const sim::Recording& r, std::span<const sim::RecordingField<S>> rows, size_t width, Item&& item) {
  pyb::dict d;
  for (const sim::RecordingField<S>& f : rows)
    d[f.name] = with_element_type(f, [&](auto t) -> pyb::object {
      using T = decltype(t);
      return column<T>(r, width,
                       [&](const sim::RecordingFrame& fr, size_t i) { return element<T>(f.access.get(item(fr, i))); });
    });
  return d;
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
  using Fr = sim::RecordingFrame;
  d["uavs"] = columns(r, sim::recording_uav_fields(), U,
                      [](const Fr& f, size_t i) -> const sim::UavState& { return f.uavs[i]; });
  pyb::dict tracks;
  for (int t = 0; t < 2; ++t) {
    const size_t T = size_t(h.team_size[1 - t]);
    for (const sim::RecordingFrame& f : r.frames)
      if (f.tracks[t].size() != T) throw pyb::value_error("replay frame " + std::to_string(f.step) + ": track count differs from the header");
    tracks[sim::team_name(t)] = columns(r, sim::recording_track_fields(), T,
                                        [t](const Fr& f, size_t i) -> const sim::Track& { return f.tracks[t][i]; });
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
  // Events: flat columns over every frame's events, with the frame they belong to;
  // the type as its name (sim/world/world.h event_name).
  std::vector<int32_t> ef;
  std::vector<const sim::Event*> events;
  for (size_t f = 0; f < F; ++f)
    for (const sim::Event& e : r.frames[f].events) {
      ef.push_back(int32_t(f));
      events.push_back(&e);
    }
  pyb::dict ed;
  ed["frame"] = pyb::array_t<int32_t>(pyb::ssize_t(ef.size()), ef.data());
  for (const sim::RecordingField<sim::Event>& c : sim::recording_event_fields()) {
    if (c.text == sim::Text::EventName) {
      std::vector<std::string> names;
      for (const sim::Event* e : events) names.push_back(sim::event_name(sim::EventType(c.access.get(*e).i)));
      ed[c.name] = names;
      continue;
    }
    ed[c.name] = with_element_type(c, [&](auto t) -> pyb::object {
      using T = decltype(t);
      pyb::array_t<T> col(pyb::ssize_t(events.size()));
      for (size_t k = 0; k < events.size(); ++k) col.mutable_data()[k] = element<T>(c.access.get(*events[k]));
      return col;
    });
  }
  d["events"] = ed;
  d["capture"] = columns(r, sim::recording_capture_fields<Fr>(), 1, [](const Fr& f, size_t) -> const Fr& { return f; });
  return d;
}

}  // namespace

// Used by bind_render.cpp.
std::shared_ptr<sim::Recording> recording_of(const pyb::object& handle) { return handle.cast<RecordingHandle&>().recording; }

void bind_recording(pybind11::module_& m) {
  pyb::class_<RecordingHandle>(m, "RecordingHandle")
      .def("arrays", [](const RecordingHandle& h) { return recording_arrays(*h.recording); })
      .def("verify",
           [](const RecordingHandle& h) {
             pyb::gil_scoped_release nogil;
             return sim::verify_recording(*h.recording);
           })
      .def("to_json", [](const RecordingHandle& h) { return sim::recording_to_json(*h.recording); })
      .def("to_csv", [](const RecordingHandle& h) { return sim::recording_to_csv(*h.recording); })
      .def_property_readonly("num_frames", [](const RecordingHandle& h) { return h.recording->frames.size(); });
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
