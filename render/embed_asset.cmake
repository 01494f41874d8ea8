# render/embed_asset.cmake — turns an asset file into a C++ source at build time so
# the renderer never depends on files beside the binary (it runs from any
# directory). Run as: cmake -DINPUT=f -DOUTPUT=f.cpp -DSYMBOL=name -P embed_asset.cmake
file(READ "${INPUT}" hex HEX)
string(LENGTH "${hex}" hex_len)
math(EXPR size "${hex_len} / 2")
string(REGEX REPLACE "([0-9a-f][0-9a-f])" "0x\\1," bytes "${hex}")
# Break the initialiser into lines of 32 bytes so compilers and diffs stay happy.
string(REGEX REPLACE "((0x[0-9a-f][0-9a-f],){32})" "\\1\n" bytes "${bytes}")
file(WRITE "${OUTPUT}.tmp"
"// Generated from ${INPUT} by render/embed_asset.cmake. Do not edit.\n"
"#include <cstddef>\n"
"namespace skyisle::render::assets {\n"
"extern const unsigned char ${SYMBOL}[];\n"
"extern const std::size_t ${SYMBOL}_size;\n"
"alignas(4) const unsigned char ${SYMBOL}[] = {\n${bytes}\n0x00};\n"
"const std::size_t ${SYMBOL}_size = ${size};\n"
"}  // namespace skyisle::render::assets\n")
file(RENAME "${OUTPUT}.tmp" "${OUTPUT}")
