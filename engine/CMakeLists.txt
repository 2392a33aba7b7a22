# Vulkan and data, no algorithms.
include(${CMAKE_CURRENT_SOURCE_DIR}/io/sources.cmake)
list(TRANSFORM VISTF_IO_SOURCES PREPEND ${CMAKE_SOURCE_DIR}/)
include(${CMAKE_CURRENT_SOURCE_DIR}/tf/interop/sources.cmake)
list(TRANSFORM VISTF_TF_INTEROP_SOURCES PREPEND ${CMAKE_SOURCE_DIR}/)
target_sources(vistf_engine PRIVATE
  ${VISTF_IO_SOURCES}
  ${VISTF_TF_INTEROP_SOURCES}
  tf/interop/foreign_tf.cpp
  tf/interop/vtk_table.cpp
  volume/texture_encoding.cpp
  volume/volume_stats.cpp
  gpu/context.cpp
  gpu/buffer.cpp
  gpu/image3d.cpp
  gpu/compute_pipeline.cpp
  gpu/gpu_timer.cpp
  gpu/barriers.cpp
  gpu/sequence.cpp
  gpu/slabs.cpp
  gpu/backend.cpp
  tf/transfer_function.cpp
  tf/tf_widgets.cpp
  render/camera.cpp
  render/view_frame.cpp
  render/render_inputs.cpp
  render/reference_renderer.cpp
  render/gpu_renderer.cpp
  render/gpu_volume.cpp
  render/device_volume.cpp
  render/image_io.cpp
  render/text.cpp
  render/pictures_beside.cpp
  render/exposure.cpp
  render/plot.cpp
)
# vulkan_raii.hpp is large: precompile it once for every engine source (compute/CMakeLists.txt
# does the same for its GPU sources only).
target_precompile_headers(vistf_engine PRIVATE <vulkan/vulkan_raii.hpp>)

# The backend choice (--backend) is plain C++; with VISTF_CUDA it asks cudart for a device.
# TARGET_DIRECTORY: source properties are seen by the directory that made the target (the root).
set_source_files_properties(gpu/backend.cpp TARGET_DIRECTORY vistf_engine PROPERTIES SKIP_PRECOMPILE_HEADERS ON)
if(VISTF_CUDA)
  # cuda_device.cpp: the CUDA device of a Vulkan context's GPU, by UUID (CUDA builds only).
  target_sources(vistf_engine PRIVATE gpu/cuda_device.cpp)
  set_property(SOURCE gpu/backend.cpp TARGET_DIRECTORY vistf_engine APPEND PROPERTY COMPILE_DEFINITIONS VISTF_HAS_CUDA=1)
  target_link_libraries(vistf_engine PRIVATE CUDA::cudart)
endif()
