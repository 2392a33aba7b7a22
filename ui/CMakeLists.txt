# Front ends: the `vistf` command line (headless renderer and tool), the viewer and the Python
# module.
add_executable(vistf
  cli/main.cpp
  cli/arg_parser.cpp
  cli/report.cpp
  cli/tell.cpp
  cli/stderr_progress.cpp
  cli/volume_options.cpp
  cli/cmd_devices.cpp
  cli/cmd_info.cpp
  cli/cmd_render.cpp
  cli/cmd_ncut.cpp
  cli/cmd_cluster.cpp
  cli/cmd_rules.cpp
  cli/cmd_tf.cpp
  cli/view_options.cpp
  cli/cmd_auto_tf.cpp
  cli/cmd_attention.cpp
  cli/attention_inputs.cpp
)
target_link_libraries(vistf PRIVATE vistf_core)
vistf_warnings(vistf)
# Other tools call build/vistf: keep it at the top of the build tree.
set_target_properties(vistf PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

# The desktop viewer: GLFW + Vulkan swapchain + Dear ImGui (Debian's libimgui-dev ships the
# library and, as sources, the GLFW and Vulkan backends, compiled here).
find_package(glfw3 3.3 REQUIRED)
find_path(IMGUI_INCLUDE_DIR imgui.h PATH_SUFFIXES imgui REQUIRED)
find_library(IMGUI_LIBRARY imgui REQUIRED)
set(IMGUI_BACKENDS /usr/share/doc/libimgui-dev/examples/backends CACHE PATH "Dear ImGui's backend sources")
add_library(vistf_imgui_backends STATIC ${IMGUI_BACKENDS}/imgui_impl_glfw.cpp ${IMGUI_BACKENDS}/imgui_impl_vulkan.cpp)
target_include_directories(vistf_imgui_backends SYSTEM PUBLIC ${IMGUI_INCLUDE_DIR} ${IMGUI_INCLUDE_DIR}/backends)
target_link_libraries(vistf_imgui_backends PUBLIC ${IMGUI_LIBRARY} ${STB_LIBRARY} glfw Vulkan::Vulkan)

# What the viewer does without a window (scripts, camera gestures) is a library the unit
# tests link too.
# Everything of the viewer that needs no window (the scene and the jobs included), so that the
# tests can drive it directly.
add_library(vistf_viewer_logic STATIC viewer/script.cpp viewer/script_requests.cpp viewer/camera_control.cpp viewer/tf_editor.cpp viewer/cluster_view.cpp viewer/attention_view.cpp
            viewer/rules_view.cpp viewer/scene.cpp viewer/auto_tf_job.cpp viewer/worker_job.cpp viewer/tf_export_view.cpp viewer/tf_export_job.cpp
            viewer/cluster_run.cpp)
target_link_libraries(vistf_viewer_logic PUBLIC vistf_core)
vistf_warnings(vistf_viewer_logic)

add_executable(vistf-viewer
  viewer/main.cpp
  viewer/app.cpp
  viewer/controller.cpp
  viewer/controller_clusters.cpp
  viewer/controller_export.cpp
  viewer/controller_rules.cpp
  viewer/script_runner.cpp
  viewer/views.cpp
  viewer/presenter.cpp
  viewer/presenter_setup.cpp
  viewer/picture_layer.cpp
  viewer/panels.cpp
  viewer/panels_tf.cpp
  viewer/panels_tasks.cpp
  viewer/panels_clusters.cpp
)
target_link_libraries(vistf-viewer PRIVATE vistf_viewer_logic vistf_imgui_backends)
vistf_warnings(vistf-viewer)
set_target_properties(vistf-viewer PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

# The Python module, where it can be loaded: not in the sanitizer build, whose ASan runtime a
# Python interpreter would have to preload (that build's tests say so by its absence).
option(VISTF_PYTHON "Build the Python module vistf (pybind11) into build/python" ON)
if(VISTF_PYTHON AND NOT VISTF_SANITIZE)
  add_subdirectory(python)
endif()
