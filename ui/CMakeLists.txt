# Front ends: the `vistf` command line (headless renderer and tool) and, later, the viewer.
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
  cli/view_options.cpp
  cli/cmd_auto_tf.cpp
  cli/cmd_attention.cpp
  cli/attention_inputs.cpp
)
target_link_libraries(vistf PRIVATE vistf_core)
vistf_warnings(vistf)
# Other tools call build/vistf: keep it at the top of the build tree.
set_target_properties(vistf PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
