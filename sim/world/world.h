// sim/world/world.h — the mutable state of one battle (MuJoCo's mjData idea) and the
// events of the last step. Owned by an Arena; read by policies, the recorder and
// the renderer; never changed by them.
#pragma once
#include <cstdint>
#include <vector>

#include "sim/world/types.h"

namespace skyisle::sim {

struct UavState {
  // Kinematics (paper 3.2): position u, heading rad CCW from +x, roll rad, speed u/step.
  float x = 0, y = 0, heading = 0, roll = 0, speed = 0;
  float hp = 0;
  UavType type = UavType::Fighter;
  uint8_t team = 0;           // 0 red, 1 blue
  bool alive = false;
  int16_t missiles = 0;
  int16_t cooldown = 0;       // steps until the next shot is allowed
  int16_t radar = 0;          // 0 off, 1..K frequency in use this step
  int16_t jammer = 0;         // 0 off, 1..K spot, K+1 barrage (fighters)
  float radar_range = 0;      // effective range this step, after jamming
  int16_t death_step = -1;    // step at which it was destroyed (-1 alive); clamps at 32767
};

// What a team knows of one enemy slot (the shared team picture: the union of the team's radars).
struct Track {
  bool seen = false;          // detected by some friendly radar (possibly k steps late)
  float x = 0, y = 0, heading = 0;  // as detected (noise applied when configured)
  int16_t radar = 0;          // enemy radar frequency observed (0 unknown/off)
  int16_t last_seen_step = -1;
  bool passive = false;       // a friendly jammer receiver senses this enemy's radar
  float passive_bearing = 0;  // rad, world frame, from the sensing unit below
  int16_t passive_unit = -1;  // friendly slot (team-local) whose receiver sensed it
};

enum class EventType : uint8_t {
  Detect,          // unit newly detects enemy `target` (paper Table 1 detection reward)
  Shot,            // valid attack launched at `target`
  Hit,             // shot resolved as a hit (value = damage)
  Miss,            // shot resolved as a miss
  InvalidAttack,   // attack action on an invalid target (paper: failed attack)
  Kill,            // `unit` destroyed `target`
  Destroyed,       // `unit` was destroyed (by `target`, or -1 for a crash)
  Crash,           // `unit` flew into solid terrain
  Jam,             // `unit` jams enemy `target`'s radar this step (value = range factor)
  Captured,        // team `team` captured the objective
};
// The names replays, `replay export`, the replay viewer and the Python module use.
inline const char* event_name(EventType t) {
  switch (t) {
    case EventType::Detect: return "detect";
    case EventType::Shot: return "shot";
    case EventType::Hit: return "hit";
    case EventType::Miss: return "miss";
    case EventType::InvalidAttack: return "invalid_attack";
    case EventType::Kill: return "kill";
    case EventType::Destroyed: return "destroyed";
    case EventType::Crash: return "crash";
    case EventType::Jam: return "jam";
    case EventType::Captured: return "captured";
  }
  return "unknown";
}


struct Event {
  EventType type;
  uint8_t team;      // team of `unit`
  int16_t unit;      // team-local slot 0..N-1
  int16_t target;    // enemy team-local slot, or -1
  float value = 0;
};

enum class Outcome : int8_t { Loss = -1, Draw = 0, Win = 1 };
enum class EndReason : uint8_t { None, Elimination, Capture, TimeLimit };

// The names replays, JSON output and the Python module use for them.
inline const char* outcome_name(Outcome o) {
  return o == Outcome::Win ? "win" : o == Outcome::Loss ? "loss" : "draw";
}
inline const char* end_reason_name(EndReason r) {
  switch (r) {
    case EndReason::None: return "none";
    case EndReason::Elimination: return "elimination";
    case EndReason::Capture: return "capture";
    case EndReason::TimeLimit: return "time_limit";
  }
  return "none";
}

struct WorldState {
  int step = 0;
  int team_size[2] = {0, 0};
  std::vector<UavState> uavs;       // red slots 0..N-1 then blue slots 0..M-1
  std::vector<Track> tracks[2];     // tracks[t][e]: team t's picture of enemy slot e
  std::vector<float> reward;        // per uav, this step (after allocation mode)
  std::vector<float> episode_reward;// per uav, summed
  std::vector<Event> events;        // this step's events (capacity reserved once)

  // Objective island (sim/world/capture.h). progress in [0, 1] for `holder`.
  int capture_holder = -1;          // team whose progress is stored, -1 none
  float capture_progress = 0;
  bool contested = false;
  int captured_by = -1;

  bool terminated = false;          // elimination or capture (a terminal state)
  bool truncated = false;           // max_steps reached (a time limit, not terminal)
  EndReason end_reason = EndReason::None;
  int winner = -1;                  // -1 draw / not over

  int slot(int team, int unit) const { return team == 0 ? unit : team_size[0] + unit; }
  const UavState& uav(int team, int unit) const { return uavs[size_t(slot(team, unit))]; }
  int alive_count(int team) const;
  bool done() const { return terminated || truncated; }
};

}  // namespace skyisle::sim
