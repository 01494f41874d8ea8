// sim/world/observation.h — fixed-length observation vectors per unit type (paper 3.3
// (4)-(5), posture reconstruction). The index map (which float means what) is
// documented beside the layout in observation.cpp and in README.md; the trainer
// builds its actor inputs on this struct and nothing else.
#pragma once
#include <string>
#include <vector>

#include "sim/world/types.h"

namespace skyisle::sim {

// Offsets of the blocks of one unit's observation vector. All values are
// normalised to about [-1, 1]; absent slots are zero with their mask float 0.
struct ObservationLayout {
  UavType type = UavType::Fighter;
  int own = 0, own_size = 0;            // own state block
  int friends = 0, friend_stride = 0, friend_count = 0;
  int enemies = 0, enemy_stride = 0, enemy_count = 0;
  int objective = 0, objective_size = 0;
  int size = 0;                         // total floats
  // Human-readable name of every index ("enemy[3].seen"), for docs and `policy act`.
  std::vector<std::string> names;
};

}  // namespace skyisle::sim
