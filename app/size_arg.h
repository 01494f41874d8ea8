// app/size_arg.h — the `--size WxH` option of every command that draws
// (render, gui, edit, bench render, bench ui): one parse, one error, exit 2.
#pragma once
#include <stdexcept>
#include <string>

#include "app/commands.h"
#include "render/camera.h"

namespace skyisle::app {

struct PixelSize {
  int width = 0, height = 0;
};

// Parses WxH with render::parse_size; a malformed or out-of-range value
// throws CliError naming --size, exit code 2 (a usage error).
inline PixelSize size_arg_or_throw(const std::string& text) {
  PixelSize s;
  try {
    render::parse_size(text, "--size", &s.width, &s.height);
  } catch (const std::invalid_argument& e) {
    throw CliError(e.what(), 2);
  }
  return s;
}

}  // namespace skyisle::app
