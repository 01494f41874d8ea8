// sim/recording/recording_fields.cpp — the rows of the recording field table (see
// recording_fields.h). Row order is byte order in the file; names are what
// `skyisle replay export` and skyisle.Replay call the fields. Counters are
// 16-bit in the file (the scenario ranges keep them there, sim/scenario/scenario_fields.cpp).
#include "sim/recording/recording_fields.h"

#include <array>

#include "sim/recording/recording.h"

namespace skyisle::sim {

std::span<const RecordingField<UavState>> recording_uav_fields() {
  using U = UavState;
  static constexpr auto f = std::to_array<RecordingField<U>>({
      {.name = "x", .wire = Wire::F32, .access = member<&U::x>(), .csv = true},
      {.name = "y", .wire = Wire::F32, .access = member<&U::y>(), .csv = true},
      {.name = "heading", .wire = Wire::F32, .access = member<&U::heading>(), .csv = true},
      {.name = "roll", .wire = Wire::F32, .access = member<&U::roll>(), .csv = true},
      {.name = "speed", .wire = Wire::F32, .access = member<&U::speed>(), .csv = true},
      {.name = "hp", .wire = Wire::F32, .access = member<&U::hp>(), .csv = true},
      {.name = "type", .wire = Wire::U8, .access = member<&U::type>(), .text = Text::UavTypeName,
       .place = Place::Identity, .check = Check::UavType, .csv = true},
      {.name = "team", .wire = Wire::U8, .access = member<&U::team>(), .text = Text::TeamName,
       .place = Place::Address, .check = Check::SlotTeam, .csv = true},
      {.name = "alive", .wire = Wire::U8, .access = member<&U::alive>(), .text = Text::Flag,
       .place = Place::Identity, .check = Check::Flag, .csv = true},
      {.name = "missiles", .wire = Wire::I16, .access = member<&U::missiles>(), .csv = true},
      {.name = "cooldown", .wire = Wire::I16, .access = member<&U::cooldown>()},
      {.name = "radar", .wire = Wire::I16, .access = member<&U::radar>(), .csv = true},
      {.name = "jammer", .wire = Wire::I16, .access = member<&U::jammer>(), .csv = true},
      {.name = "radar_range", .wire = Wire::F32, .access = member<&U::radar_range>()},
      {.name = "death_step", .wire = Wire::I16, .access = member<&U::death_step>()},
  });
  return f;
}

std::span<const RecordingField<Track>> recording_track_fields() {
  using T = Track;
  static constexpr auto f = std::to_array<RecordingField<T>>({
      {.name = "seen", .wire = Wire::U8, .access = member<&T::seen>(), .text = Text::Flag},
      {.name = "x", .wire = Wire::F32, .access = member<&T::x>()},
      {.name = "y", .wire = Wire::F32, .access = member<&T::y>()},
      {.name = "heading", .wire = Wire::F32, .access = member<&T::heading>()},
      {.name = "radar", .wire = Wire::I16, .access = member<&T::radar>()},
      {.name = "last_seen_step", .wire = Wire::I16, .access = member<&T::last_seen_step>()},
      {.name = "passive", .wire = Wire::U8, .access = member<&T::passive>(), .text = Text::Flag},
      {.name = "passive_bearing", .wire = Wire::F32, .access = member<&T::passive_bearing>()},
      {.name = "passive_unit", .wire = Wire::I16, .access = member<&T::passive_unit>()},
  });
  return f;
}

std::span<const RecordingField<UavAction>> recording_action_fields() {
  using A = UavAction;
  static constexpr auto f = std::to_array<RecordingField<A>>({
      {.name = "roll_rate", .wire = Wire::F32, .access = member<&A::roll_rate>()},
      {.name = "thrust", .wire = Wire::F32, .access = member<&A::thrust>()},
      {.name = "radar", .wire = Wire::I16, .access = member<&A::radar>()},
      {.name = "jammer", .wire = Wire::I16, .access = member<&A::jammer>()},
      {.name = "attack", .wire = Wire::I16, .access = member<&A::attack>()},
  });
  return f;
}

std::span<const RecordingField<Event>> recording_event_fields() {
  using E = Event;
  static constexpr auto f = std::to_array<RecordingField<E>>({
      {.name = "type", .wire = Wire::U8, .access = member<&E::type>(), .text = Text::EventName,
       .check = Check::EventType},
      {.name = "team", .wire = Wire::U8, .access = member<&E::team>(), .text = Text::TeamName, .check = Check::Team},
      {.name = "unit", .wire = Wire::I16, .access = member<&E::unit>()},
      {.name = "target", .wire = Wire::I16, .access = member<&E::target>()},
      {.name = "value", .wire = Wire::F32, .access = member<&E::value>()},
  });
  return f;
}

namespace {
// The capture rows, once, for the arena's state and a recorded frame (the
// members have the same names in both).
template <class S>
constexpr auto capture_rows() {
  return std::to_array<RecordingField<S>>({
      {.name = "holder", .wire = Wire::I8, .access = member<&S::capture_holder>()},
      {.name = "progress", .wire = Wire::F32, .access = member<&S::capture_progress>()},
      {.name = "contested", .wire = Wire::U8, .access = member<&S::contested>(), .text = Text::Flag},
      {.name = "captured_by", .wire = Wire::I8, .access = member<&S::captured_by>()},
  });
}
}  // namespace

template <>
std::span<const RecordingField<WorldState>> recording_capture_fields<WorldState>() {
  static constexpr auto f = capture_rows<WorldState>();
  return f;
}
template <>
std::span<const RecordingField<RecordingFrame>> recording_capture_fields<RecordingFrame>() {
  static constexpr auto f = capture_rows<RecordingFrame>();
  return f;
}

}  // namespace skyisle::sim
