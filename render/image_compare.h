// render/image_compare.h — tolerant image comparison for the snapshot tests
// (tests/render/, tests/app/): a pixel differs when any channel differs by more
// than `channel_threshold`; the images match when at most `max_fraction` of the
// pixels differ.
#pragma once
#include <string>

#include "render/image.h"

namespace skyisle::render {

struct CompareOptions {
  int channel_threshold = 24;   // 0..255 per channel (RGB; alpha ignored)
  double max_fraction = 0.0005; // of all pixels (128 of a 640x400 golden: a recoloured glyph set fails)
};

struct CompareResult {
  bool match = false;
  bool same_size = false;
  long differing = 0;           // pixels over the threshold
  double fraction = 0;          // differing / pixel count
  int max_delta = 0;            // largest channel difference seen
  Image diff;                   // expected dimmed, differing pixels in magenta (same size only)
  std::string summary() const;  // "312 of 256000 pixels (0.12%) differ, max channel delta 140"
};

CompareResult compare_images(const Image& actual, const Image& expected, const CompareOptions& opt = {});

}  // namespace skyisle::render
