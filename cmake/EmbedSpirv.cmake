# Script mode: turn a .spv file into a C++ source defining vistf::spirv::<NAME>.
file(READ ${SPV} hex HEX)
string(LENGTH "${hex}" n)
math(EXPR rem "${n} % 8")
if(NOT rem EQUAL 0 OR n EQUAL 0)
  message(FATAL_ERROR "${SPV} is not a whole number of 32-bit words")
endif()
# SPIR-V words are little-endian in the file: reorder the bytes of each word.
string(REGEX REPLACE "(..)(..)(..)(..)" "0x\\4\\3\\2\\1u," words "${hex}")
file(WRITE ${OUT}
  "#include <cstdint>\n#include <span>\nnamespace vistf::spirv {\n"
  "static const std::uint32_t ${NAME}_words[] = {${words}};\n"
  "extern const std::span<const std::uint32_t> ${NAME};\n"
  "const std::span<const std::uint32_t> ${NAME}{${NAME}_words};\n}\n")
