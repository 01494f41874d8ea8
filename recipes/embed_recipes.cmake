# recipes/embed_recipes.cmake — turns every recipes/NAME.json into one C++ source
# at build time (rl/CMakeLists.txt), so `skyisle train --recipe NAME` works from
# any directory (as render/embed_asset.cmake does for the renderer's assets).
# Run as: cmake -DDIR=recipes -DOUTPUT=f.cpp -P embed_recipes.cmake
file(GLOB files "${DIR}/*.json")
list(SORT files)
set(arrays "")
set(rows "")
set(i 0)
foreach(f ${files})
  get_filename_component(name "${f}" NAME_WE)
  file(READ "${f}" hex HEX)
  string(LENGTH "${hex}" hex_len)
  math(EXPR size "${hex_len} / 2")
  string(REGEX REPLACE "([0-9a-f][0-9a-f])" "0x\\1," bytes "${hex}")
  string(REGEX REPLACE "((0x[0-9a-f][0-9a-f],){32})" "\\1\n" bytes "${bytes}")
  string(APPEND arrays "const unsigned char recipe_${i}[] = {\n${bytes}\n0x00};\n")
  string(APPEND rows "    {\"${name}\", recipe_${i}, ${size}},\n")
  math(EXPR i "${i} + 1")
endforeach()
file(WRITE "${OUTPUT}.tmp"
"// Generated from recipes/*.json by recipes/embed_recipes.cmake. Do not edit.\n"
"#include \"rl/train_recipe.h\"\n"
"namespace skyisle::rl {\n"
"namespace {\n${arrays}}  // namespace\n"
"const EmbeddedRecipe kEmbeddedRecipes[] = {\n${rows}};\n"
"const std::size_t kEmbeddedRecipeCount = ${i};\n"
"}  // namespace skyisle::rl\n")
file(RENAME "${OUTPUT}.tmp" "${OUTPUT}")
