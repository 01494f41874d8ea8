// rl/train_recipe.cpp — the embedded recipes, and recipe files.
#include "rl/train_recipe.h"

#include <algorithm>

namespace skyisle::rl {
namespace {

// The recipe's "description" (checking its keys and types on the way).
std::string description_of(const std::string& text, const std::string& source) {
  TrainConfig scratch;
  std::string d;
  apply_config_json(scratch, text, source, nullptr, &d);
  return d;
}

bool names_a_file(const std::string& s) {
  return s.find('/') != std::string::npos || (s.size() > 5 && s.compare(s.size() - 5, 5, ".json") == 0);
}

}  // namespace

std::vector<Recipe> shipped_recipes() {
  std::vector<Recipe> out;
  for (std::size_t i = 0; i < kEmbeddedRecipeCount; ++i) {
    const EmbeddedRecipe& e = kEmbeddedRecipes[i];
    Recipe r;
    r.name = e.name;
    r.text.assign(reinterpret_cast<const char*>(e.data), e.size);
    r.description = description_of(r.text, "recipe " + r.name);
    out.push_back(std::move(r));
  }
  std::sort(out.begin(), out.end(), [](const Recipe& a, const Recipe& b) { return a.name < b.name; });
  return out;
}

Recipe find_recipe(const std::string& name_or_path) {
  if (names_a_file(name_or_path)) {
    Recipe r{name_or_path, "", read_config_text(name_or_path, "recipe file")};
    r.description = description_of(r.text, name_or_path);
    return r;
  }
  std::string names;
  for (Recipe& r : shipped_recipes()) {
    if (r.name == name_or_path) return r;
    names += (names.empty() ? "" : ", ") + r.name;
  }
  throw ConfigError("unknown recipe '" + name_or_path + "' (shipped: " + names + "; or a path to a recipe file)");
}

void apply_recipe(TrainConfig& c, const Recipe& r, std::vector<std::string>* given) {
  std::string description;
  apply_config_json(c, r.text, names_a_file(r.name) ? r.name : "recipe " + r.name, given, &description);
}

}  // namespace skyisle::rl
