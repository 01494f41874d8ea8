// sim/io/json_depth.h — deepest bracket nesting of a JSON text, strings skipped: a
// linear pre-scan, so a file with absurdly nested brackets (a fuzzer's favourite)
// is refused before a recursive parser builds it and runs out of stack. Used by
// the readers of untrusted files whose JSON has a known, shallow shape (.skyrep
// header and trailer, safetensors header).
#pragma once
#include <algorithm>
#include <string_view>

namespace skyisle::sim {

inline int json_depth(std::string_view text) {
  int depth = 0, max_depth = 0;
  bool in_string = false;
  for (size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (in_string) {
      if (c == '\\') ++i;
      else if (c == '"') in_string = false;
    } else if (c == '"') {
      in_string = true;
    } else if (c == '{' || c == '[') {
      max_depth = std::max(max_depth, ++depth);
    } else if (c == '}' || c == ']') {
      --depth;
    }
  }
  return max_depth;
}

}  // namespace skyisle::sim
