// sim/world/capture.cpp — see capture.h.
#include "sim/world/capture.h"

#include <algorithm>

namespace skyisle::sim {

void CaptureTracker::reset(int capture_steps, int decay_steps) {
  const int64_t c = std::max(1, capture_steps);
  const int64_t d = std::max(1, decay_steps);
  full_ = c * d;
  up_ = d;    // full_/capture_steps
  down_ = c;  // full_/decay_steps
  ticks_ = 0;
  holder_ = -1;
  contested_ = false;
  captured_by_ = -1;
}

int CaptureTracker::update(int red_inside, int blue_inside) {
  if (captured_by_ >= 0) return -1;
  contested_ = red_inside > 0 && blue_inside > 0;
  if (contested_) return -1;  // frozen
  if (red_inside == 0 && blue_inside == 0) {
    ticks_ = std::max<int64_t>(0, ticks_ - down_);
    if (ticks_ == 0) holder_ = -1;
    return -1;
  }
  const int team = red_inside > 0 ? 0 : 1;
  if (holder_ >= 0 && holder_ != team) {
    // Undo the rival's progress first, at the capture rate.
    ticks_ = std::max<int64_t>(0, ticks_ - up_);
    if (ticks_ == 0) holder_ = team;
    return -1;
  }
  holder_ = team;
  ticks_ = std::min(full_, ticks_ + up_);
  if (ticks_ >= full_) {
    captured_by_ = team;
    return team;
  }
  return -1;
}

}  // namespace skyisle::sim
