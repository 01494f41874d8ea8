// sim/recording/recording_fields.h — the one table of what a `.skyrep` frame record holds
// for each UAV, track, action and event, and for the capture state. Every field
// is one row: its name (the JSON key, the CSV column, the numpy column and the
// word verify reports), its binary type, how it is read from and written into
// the struct, how the exports spell it and what the reader refuses. The writer,
// the reader (and its length checks: an item's byte count is the sum of its
// rows), verify, the JSON and CSV exports (sim/recording/recording.cpp) and the Python
// column arrays (python/src/bind_recording.cpp) all walk these rows, so the rows
// are the file layout of sim/recording/recording.h: adding a field is one member plus one
// row in sim/recording/recording_fields.cpp (and a format version bump).
// Model: sim/scenario/scenario_fields.h, the table of scenario parameters.
#pragma once
#include <cstddef>
#include <cstdint>
#include <initializer_list>
#include <span>
#include <type_traits>

#include "sim/world/action.h"
#include "sim/world/world.h"

namespace skyisle::sim {

struct RecordingFrame;

// Binary type of a field in the file (little-endian, sim/io/binary_io.h).
enum class Wire : uint8_t { U8, I8, I16, F32 };

constexpr size_t wire_bytes(Wire w) {
  switch (w) {
    case Wire::U8:
    case Wire::I8: return 1;
    case Wire::I16: return 2;
    case Wire::F32: return 4;
  }
  return 0;
}

// A field's value on its way between the struct and the file: a float keeps
// its bit pattern in `f`, every other type its integer value in `i`.
struct WireValue {
  int64_t i = 0;
  float f = 0.0f;
};

// How the JSON and CSV exports spell a value (numpy gets the raw value).
enum class Text : uint8_t {
  Number,       // integers in decimal, floats as the shortest text that reads back exactly
  Flag,         // JSON true/false, CSV 1/0, a numpy bool
  TeamName,     // "red" / "blue" (sim/world/types.h team_name)
  UavTypeName,  // "fighter" / "recon"
  EventName,    // sim/world/world.h event_name
};

// Where the exports put a field. An item's JSON object and CSV row hold its
// Address rows first (the unit's team, each followed by the unit's slot in
// that team), then its Identity rows, then the rest, each group in row order.
enum class Place : uint8_t { Address, Identity, Body };

// What the reader refuses in a field. The checksum has matched by then, so
// these catch a faulty writer, not a damaged file.
enum class Check : uint8_t {
  None,
  Flag,       // 0 or 1
  UavType,    // a UavType (0 or 1)
  SlotTeam,   // the team that owns the UAV's slot (red slots first)
  Team,       // 0 or 1
  EventType,  // an EventType
};

// How a row reads a member of S and writes it back.
template <class S>
struct FieldAccess {
  WireValue (*get)(const S&);
  void (*set)(S&, WireValue);
};

template <class S>
struct RecordingField {
  const char* name;
  Wire wire;
  FieldAccess<S> access;
  Text text = Text::Number;
  Place place = Place::Body;
  Check check = Check::None;
  bool csv = false;  // a column of the CSV export (one row per UAV per frame)
};

// Access to a member of any arithmetic, bool or enum type: the value converts
// to and from the wire value exactly as a cast would.
template <class T>
WireValue to_wire(T v) {
  WireValue w;
  if constexpr (std::is_floating_point_v<T>) w.f = float(v);
  else if constexpr (std::is_same_v<T, bool>) w.i = v ? 1 : 0;
  else if constexpr (std::is_enum_v<T>) w.i = int64_t(std::underlying_type_t<T>(v));
  else w.i = int64_t(v);
  return w;
}
template <class T>
T from_wire(WireValue w) {
  if constexpr (std::is_floating_point_v<T>) return T(w.f);
  else if constexpr (std::is_same_v<T, bool>) return w.i != 0;
  else return T(w.i);
}
template <auto M>
struct MemberOf;
template <class S, class T, T S::*M>
struct MemberOf<M> {
  using Struct = S;
  static constexpr FieldAccess<S> access() {
    return {[](const S& s) { return to_wire<T>(s.*M); }, [](S& s, WireValue w) { s.*M = from_wire<T>(w); }};
  }
};
// Row helper: member<&UavState::x>().
template <auto M>
constexpr FieldAccess<typename MemberOf<M>::Struct> member() {
  return MemberOf<M>::access();
}

std::span<const RecordingField<UavState>> recording_uav_fields();
std::span<const RecordingField<Track>> recording_track_fields();
std::span<const RecordingField<UavAction>> recording_action_fields();
std::span<const RecordingField<Event>> recording_event_fields();
// The capture state is read from the arena's WorldState when writing and held
// in a RecordingFrame when reading; both tables are the same rows (row k of one
// is row k of the other).
template <class S>
std::span<const RecordingField<S>> recording_capture_fields();
template <>
std::span<const RecordingField<WorldState>> recording_capture_fields<WorldState>();
template <>
std::span<const RecordingField<RecordingFrame>> recording_capture_fields<RecordingFrame>();

// Calls v(row) for the rows in the order the exports write them (Place).
template <class S, class V>
void for_each_in_export_order(std::span<const RecordingField<S>> rows, V&& v) {
  for (Place p : {Place::Address, Place::Identity, Place::Body})
    for (const RecordingField<S>& f : rows)
      if (f.place == p) v(f);
}

// Bytes one item takes in a frame record: the sum of its rows' wire types.
template <class S>
size_t item_bytes(std::span<const RecordingField<S>> rows) {
  size_t n = 0;
  for (const auto& f : rows) n += wire_bytes(f.wire);
  return n;
}

}  // namespace skyisle::sim
