// rl/train_recipe.h — recipes: named training configs shipped as
// recipes/NAME.json and embedded into the binary at build time
// (recipes/embed_recipes.cmake), so `skyisle train SCENARIO --recipe NAME` works
// from any directory (docs/training.md "Recipes"). A recipe is a partial
// config.json plus a one-line "description"; it is applied over the defaults,
// and --config, flags and --set override it.
#pragma once
#include <cstddef>
#include <string>
#include <vector>

#include "rl/train_config.h"

namespace skyisle::rl {

// One embedded file (the generated source defines the table).
struct EmbeddedRecipe {
  const char* name;
  const unsigned char* data;
  std::size_t size;
};
extern const EmbeddedRecipe kEmbeddedRecipes[];
extern const std::size_t kEmbeddedRecipeCount;

struct Recipe {
  std::string name;         // NAME, or the path it was read from
  std::string description;  // the "description" field ("" when absent)
  std::string text;         // the JSON
};

// The shipped recipes, sorted by name.
std::vector<Recipe> shipped_recipes();

// A shipped recipe by NAME, or a recipe file when the argument names one (it
// contains '/' or ends in .json). Throws ConfigError listing the shipped names.
Recipe find_recipe(const std::string& name_or_path);

// Sets the recipe's keys on `c` (not validated; `given` collects the keys set).
void apply_recipe(TrainConfig& c, const Recipe& r, std::vector<std::string>* given = nullptr);

}  // namespace skyisle::rl
