# Included from the top level: custom-command outputs must live in the directory of the
# target that compiles them.
# Transfer-function presets from assets/tf, embedded so build/vistf finds them anywhere.
file(GLOB VISTF_PRESETS CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/assets/tf/*.json)
set(presets_cpp ${CMAKE_BINARY_DIR}/generated/presets.cpp)
add_custom_command(OUTPUT ${presets_cpp}
  COMMAND ${CMAKE_COMMAND} -DOUT=${presets_cpp} "-DFILES=${VISTF_PRESETS}" -P ${CMAKE_SOURCE_DIR}/cmake/EmbedText.cmake
  DEPENDS ${VISTF_PRESETS} ${CMAKE_SOURCE_DIR}/cmake/EmbedText.cmake
  COMMENT "embed transfer-function presets" VERBATIM)
target_sources(vistf_engine PRIVATE ${presets_cpp} ${CMAKE_SOURCE_DIR}/engine/tf/presets.cpp)
