# Turns a SPIR-V binary into a C++ source holding it as a uint32_t array, so binaries carry their shaders.
# Usage: cmake -DSPV=in.spv -DOUT=out.cpp -DNAME=symbol -P embed_spirv.cmake
file(READ ${SPV} hex HEX)
string(LENGTH "${hex}" len)
math(EXPR words "${len} / 8")
# SPIR-V is little-endian 32-bit words: twelve words a line, each with its four bytes reversed. Two
# regular expressions over the whole text: a loop of string(SUBSTRING) copies the text once per word, which took
# minutes for a 200 KB shader.
string(REGEX REPLACE "(................................................................................................)" "\\1\n" hex "${hex}")
string(REGEX REPLACE "([0-9a-f][0-9a-f])([0-9a-f][0-9a-f])([0-9a-f][0-9a-f])([0-9a-f][0-9a-f])" "0x\\4\\3\\2\\1u," body "${hex}")
file(WRITE ${OUT} "// Generated from ${SPV}; do not edit.\n#include <cstddef>\n#include <cstdint>\nnamespace pv {\nextern const std::uint32_t ${NAME}[] = {\n${body}\n};\nextern const std::size_t ${NAME}_words = ${words};\n}\n")
