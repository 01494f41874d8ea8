// sim/io/close_names.h — how close two names are, for the "did you mean"
// suggestions of misspelt keys (scenario fields in sim/scenario/scenario_json.cpp,
// training config keys in rl/train_config.cpp).
#pragma once
#include <cstddef>
#include <string_view>

namespace skyisle::sim {

// Levenshtein distance: the fewest single-character insertions, deletions and
// substitutions that turn `a` into `b`.
size_t edit_distance(std::string_view a, std::string_view b);

}  // namespace skyisle::sim
