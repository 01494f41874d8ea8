// sim/world/side_frame.cpp — see side_frame.h.
#include "sim/world/side_frame.h"

namespace skyisle::sim {

UavAction to_world_action(const UavAction& a, int team) {
  UavAction w = a;
  if (team == 1) w.roll_rate = -a.roll_rate;
  return w;
}

}  // namespace skyisle::sim
