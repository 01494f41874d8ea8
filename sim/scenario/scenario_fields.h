// sim/scenario/scenario_fields.h — the one table of scenario parameters. Every field of
// every JSON section is one row: its key, the struct member it fills, its
// documented range and a one-line description. The JSON reader (known keys,
// "did you mean" suggestions, typed reads), the canonical writer, the range
// checks of validate_scenario, the editor's parameter rows and the generated
// docs/scenario-reference.md all walk these rows, so adding a parameter is one
// member in sim/scenario/scenario.h plus one row in sim/scenario/scenario_fields.cpp.
// Defaults are not repeated here: they are the member initialisers of
// sim/scenario/scenario.h, read from a default-constructed Scenario.
#pragma once
#include <cstdint>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "sim/scenario/scenario.h"

namespace skyisle::sim {

// An enum member, read and written through its name table (sim/scenario/scenario.h).
template <class S>
struct EnumMember {
  int (*get)(const S&);
  void (*set)(S&, int);
  EnumNames names;
};

// One component of a Vec2 member that JSON spells as its own key (map.width).
template <class S>
struct Vec2Component {
  Vec2 S::*vec;
  int axis;  // 0 = x, 1 = y
};

template <class S>
using FieldMember = std::variant<double S::*, int S::*, uint64_t S::*, bool S::*, std::string S::*, Vec2 S::*,
                                 Vec2Component<S>, std::optional<Vec2> S::*, std::vector<Vec2> S::*, EnumMember<S>>;

// Closed interval [lo, hi] unless lo_open: (lo, hi]. For angle fields the
// bounds are degrees (the JSON unit); for Vec2 fields they bound each component.
struct FieldRange {
  double lo = 0.0;
  double hi = 0.0;
  bool lo_open = false;
  bool none = false;   // no numeric range (strings, booleans, enums)
};

// Which island shapes a field applies to; a field given for the other kind is
// reported ("only used when ...") instead of being silently ignored.
enum class Applies : uint8_t { Always, Primitive, Polygon };

template <class S>
struct Field {
  const char* key;
  FieldMember<S> member;
  FieldRange range;
  const char* doc;
  bool degrees = false;                 // radians in the struct, degrees in JSON
  Applies applies = Applies::Always;
  const char* axes[2] = {"x", "y"};     // editor labels of a Vec2's components
  const char* unit = "";                // shown in the reference ("u", "steps", "deg", ...)
};

template <auto M>
struct MemberTraits;
template <class S, class T, T S::*M>
struct MemberTraits<M> {
  using Struct = S;
  using Type = T;
};

// Row helper for enum members: enum_member<&TeamParams::formation>(kFormationNames).
template <auto M>
EnumMember<typename MemberTraits<M>::Struct> enum_member(EnumNames names) {
  using S = typename MemberTraits<M>::Struct;
  using E = typename MemberTraits<M>::Type;
  return {[](const S& s) { return int(s.*M); }, [](S& s, int v) { s.*M = E(v); }, names};
}

// The sections of a scenario in canonical order. `path` is the JSON path of the
// object holding the fields ("" = the document itself); `get` finds the struct
// it fills inside a Scenario.
template <class S>
struct Section {
  const char* path;
  const std::vector<Field<S>>* fields;
  S& (*get)(Scenario&);
  const S& (*cget)(const Scenario&);
  const char* doc;
};

const std::vector<Field<Scenario>>& document_fields();   // name, description, max_steps
const std::vector<Field<Scenario>>& map_fields();        // map.width, map.height
const std::vector<Field<Island>>& island_fields();       // islands[i].*
const std::vector<Field<TeamParams>>& team_fields();     // teams.red.*, teams.blue.*
const std::vector<Field<UavTypeParams>>& uav_fields();   // uav.fighter.*, uav.recon.*
const std::vector<Field<FlightParams>>& flight_fields();
const std::vector<Field<CombatParams>>& combat_fields();
const std::vector<Field<EwParams>>& ew_fields();
const std::vector<Field<SensingParams>>& sensing_fields();
const std::vector<Field<CaptureParams>>& capture_fields();
const std::vector<Field<RewardParams>>& reward_fields();

// Keys of the document in canonical order ("islands" is the array of
// island_fields objects, "teams" and "uav" hold two sections each).
const std::vector<const char*>& document_keys();

// Calls v(section) for every section except the islands, in canonical order.
template <class V>
void for_each_section(V&& v) {
  v(Section<Scenario>{"", &document_fields(), [](Scenario& s) -> Scenario& { return s; },
                      [](const Scenario& s) -> const Scenario& { return s; }, "The scenario itself."});
  v(Section<Scenario>{"map", &map_fields(), [](Scenario& s) -> Scenario& { return s; },
                      [](const Scenario& s) -> const Scenario& { return s; },
                      "The rectangular arena, origin at the lower-left corner, y up (map units u)."});
  v(Section<TeamParams>{"teams.red", &team_fields(), [](Scenario& s) -> TeamParams& { return s.red; },
                        [](const Scenario& s) -> const TeamParams& { return s.red; },
                        "The red side (starts on the left, paper 4.3)."});
  v(Section<TeamParams>{"teams.blue", &team_fields(), [](Scenario& s) -> TeamParams& { return s.blue; },
                        [](const Scenario& s) -> const TeamParams& { return s.blue; },
                        "The blue side (starts on the right, mirror image of red)."});
  v(Section<UavTypeParams>{"uav.fighter", &uav_fields(), [](Scenario& s) -> UavTypeParams& { return s.fighter; },
                           [](const Scenario& s) -> const UavTypeParams& { return s.fighter; },
                           "Fighter UAVs (paper Tables 3 and 4)."});
  v(Section<UavTypeParams>{"uav.recon", &uav_fields(), [](Scenario& s) -> UavTypeParams& { return s.recon; },
                           [](const Scenario& s) -> const UavTypeParams& { return s.recon; },
                           "Reconnaissance UAVs: no missiles, longer radar (paper Table 4)."});
  v(Section<FlightParams>{"flight", &flight_fields(), [](Scenario& s) -> FlightParams& { return s.flight; },
                          [](const Scenario& s) -> const FlightParams& { return s.flight; },
                          "Flight model limits (paper 3.2)."});
  v(Section<CombatParams>{"combat", &combat_fields(), [](Scenario& s) -> CombatParams& { return s.combat; },
                          [](const Scenario& s) -> const CombatParams& { return s.combat; },
                          "Missiles and hits (paper Table 4)."});
  v(Section<EwParams>{"ew", &ew_fields(), [](Scenario& s) -> EwParams& { return s.ew; },
                      [](const Scenario& s) -> const EwParams& { return s.ew; },
                      "Electronic warfare: radar frequencies and jamming."});
  v(Section<SensingParams>{"sensing", &sensing_fields(), [](Scenario& s) -> SensingParams& { return s.sensing; },
                           [](const Scenario& s) -> const SensingParams& { return s.sensing; },
                           "Radar geometry, noise and team-picture delay."});
  v(Section<CaptureParams>{"capture", &capture_fields(), [](Scenario& s) -> CaptureParams& { return s.capture; },
                           [](const Scenario& s) -> const CaptureParams& { return s.capture; },
                           "Capturing the objective island."});
  v(Section<RewardParams>{"rewards", &reward_fields(), [](Scenario& s) -> RewardParams& { return s.rewards; },
                          [](const Scenario& s) -> const RewardParams& { return s.rewards; },
                          "Reward terms for training (paper Table 1)."});
}

// The reference page of every field (docs/scenario-reference.md is this text).
std::string scenario_reference_markdown();

// "[0, 1]", "(0, 20]", "1..200" — the range as printed in messages and docs.
std::string format_range(const FieldRange& r, bool integer);

}  // namespace skyisle::sim
