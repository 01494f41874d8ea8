// render/frame_selection.h — which recorded frames `skyisle render` draws:
// every K-th frame from the first of the range, and always the range's last
// frame, so a battle's final state (its result banner) is never skipped
// whatever --every, --from and --to select.
#pragma once

namespace skyisle::render {

struct FrameSelection {
  int from = 0;   // first frame index drawn
  int last = 0;   // last frame index drawn (inclusive)
  int every = 1;  // stride from `from`

  bool contains(int i) const {
    return i >= from && i <= last && ((i - from) % every == 0 || i == last);
  }
  // Frames drawn: the stride's frames plus the last one when the stride misses it.
  int count() const { return (last - from) / every + 1 + ((last - from) % every != 0 ? 1 : 0); }
};

}  // namespace skyisle::render
