# Every shader, compiled by glslc and embedded into vistf_core: the engine's compute shaders
# and the viewer's two for its panel pictures.
# Included from the top level: custom-command outputs must live in the directory of the
# target that compiles them.
vistf_add_shaders(TARGET vistf_engine SOURCES
  ${CMAKE_SOURCE_DIR}/shaders/raycast.comp
  ${CMAKE_SOURCE_DIR}/shaders/visibility.comp
  ${CMAKE_SOURCE_DIR}/shaders/visibility_runs.comp
  ${CMAKE_SOURCE_DIR}/shaders/visibility_replay.comp
  ${CMAKE_SOURCE_DIR}/shaders/igm_histogram.comp
  ${CMAKE_SOURCE_DIR}/shaders/voxel_features.comp
  ${CMAKE_SOURCE_DIR}/shaders/som_bmu.comp
  ${CMAKE_SOURCE_DIR}/shaders/som_online.comp
  ${CMAKE_SOURCE_DIR}/shaders/cluster_assign.comp
  ${CMAKE_SOURCE_DIR}/shaders/rule_attributes.comp
  ${CMAKE_SOURCE_DIR}/shaders/local_frequency.comp
  # The viewer's panel pictures, drawn inside Dear ImGui's frame (ui/viewer/picture_layer.cpp).
  ${CMAKE_SOURCE_DIR}/shaders/picture_vert.vert
  ${CMAKE_SOURCE_DIR}/shaders/picture_frag.frag
)
