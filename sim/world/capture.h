// sim/world/capture.h — objective-island capture progress (`capture` in docs/scenario-reference.md).
// A side holds the island while it has >= 1 alive unit inside and the enemy
// none. The holder's progress rises by 1/capture_steps per held step; if the
// other side still had progress stored, that progress first decays to 0 at the
// same 1/capture_steps rate (a flip must undo the rival's work first) and only
// then does the holder start from 0. Contested (both inside): frozen. Nobody
// inside: decays by 1/decay_steps towards 0. Full progress captures.
// Progress is kept as an exact integer in units of 1/(capture_steps*decay_steps)
// so "k held steps" gives exactly k/capture_steps (no float drift).
#pragma once
#include <cstdint>

namespace skyisle::sim {

class CaptureTracker {
 public:
  void reset(int capture_steps, int decay_steps);
  // Updates with the alive counts inside the zone. Returns the capturing team
  // (0/1) on the step progress reaches full, else -1.
  int update(int red_inside, int blue_inside);

  int holder() const { return holder_; }
  double progress() const { return double(ticks_) / double(full_); }
  bool contested() const { return contested_; }
  int captured_by() const { return captured_by_; }

 private:
  int64_t full_ = 1, up_ = 1, down_ = 1;  // full scale, held increment, idle decrement
  int64_t ticks_ = 0;
  int holder_ = -1;
  bool contested_ = false;
  int captured_by_ = -1;
};

}  // namespace skyisle::sim
