# The methods: each GPU kernel beside its plain C++ reference; attention analysis is host-only.
target_sources(vistf_compute PRIVATE
  attention/map.cpp
  attention/image_files.cpp
  attention/fixation_selection.cpp
  attention/fixation_map.cpp
  attention/saliency_metrics.cpp
  attention/itti_koch.cpp
  attention/aoi.cpp
  attention/aoi_file.cpp
  attention/ranking.cpp
  attention/attention_analysis.cpp
  attention/saliency_scores.cpp
  attention/attention_score.cpp
  attention/attention_pictures.cpp
  histogram/igm_histogram.cpp
  ncut/ncut.cpp
  visibility/visibility.cpp
  visibility/visibility_bins.cpp
  visibility/host_replay.cpp
  autotf/target.cpp
  autotf/optimize.cpp
  autotf/opacity_level.cpp
  autotf/color_tf.cpp
  autotf/auto_tf.cpp
  autotf/diagnostics.cpp
  ncut/ncut_discretize.cpp
  ncut/ncut_eigen.cpp
  ncut/ncut_graph.cpp
  ncut/ncut_refine.cpp
  ncut/ncut_images.cpp
  ncut/ncut_inputs.cpp
  preprocess/background.cpp
  cluster/voxel_features.cpp
  cluster/feature_params.cpp
  cluster/som.cpp
  cluster/som_names.cpp
  cluster/som_online.cpp
  cluster/som_online_host.cpp
  cluster/cluster_assign.cpp
  cluster/label_agreement.cpp
  cluster/overview.cpp
  cluster/cluster_visibility.cpp
  cluster/importance_file.cpp
  cluster/two_level.cpp
  cluster/session.cpp
  cluster/structures.cpp
  cluster/cluster_images.cpp
  cluster/cluster_outputs.cpp
  rules/attributes.cpp
  rules/rule_params.cpp
  rules/local_frequency.cpp
  rules/rules.cpp
  rules/rule_ga.cpp
  rules/slice_labels.cpp
  rules/refinement.cpp
  rules/growing_components.cpp
  rules/interval_baseline.cpp
  rules/rule_template.cpp
  rules/template_fit.cpp
  rules/rule_tf.cpp
  rules/rule_images.cpp
  rules/rule_render.cpp
  rules/rule_outputs.cpp
  rules/rule_labels.cpp
  interop/separable_fit.cpp
  interop/tf_export.cpp
  interop/export_forms.cpp
)
# The GPU sources reuse the engine's precompiled vulkan_raii.hpp; the host-only numerics
# must not see Vulkan, not even by a forced include (tests: layering).
target_precompile_headers(vistf_compute REUSE_FROM vistf_engine)
set_source_files_properties(
  attention/map.cpp attention/image_files.cpp attention/fixation_selection.cpp attention/fixation_map.cpp
  attention/saliency_metrics.cpp attention/itti_koch.cpp attention/aoi.cpp attention/aoi_file.cpp attention/ranking.cpp attention/attention_analysis.cpp
  ncut/ncut.cpp ncut/ncut_discretize.cpp ncut/ncut_eigen.cpp ncut/ncut_graph.cpp ncut/ncut_refine.cpp preprocess/background.cpp cluster/label_agreement.cpp cluster/session.cpp cluster/feature_params.cpp autotf/target.cpp autotf/optimize.cpp autotf/color_tf.cpp
  rules/rule_params.cpp rules/rules.cpp rules/rule_ga.cpp rules/refinement.cpp rules/interval_baseline.cpp rules/rule_template.cpp rules/slice_labels.cpp rules/rule_images.cpp
  visibility/visibility_bins.cpp visibility/host_replay.cpp interop/separable_fit.cpp
  PROPERTIES SKIP_PRECOMPILE_HEADERS ON)
# The CUDA fast path (issue 37): the launch wrappers (*_cuda.cu) in a small static library of
# their own, beside their shaders' C++ references. It links no engine target, so none of the
# C++-only flags reach nvcc. -ffp-contract=off goes to its host side through -Xcompiler
# (-march=native is left out: that side only launches), and --fmad=false makes the device,
# like the host twins and the `precise` shaders, never fuse a * b + c.
# The per-thread bodies (*_body.hpp) are headers the host compiler builds too (tests/cuda).
if(VISTF_CUDA)
  add_library(vistf_cuda_kernels STATIC cluster/som_cuda.cu visibility/replay_cuda.cu)
  target_include_directories(vistf_cuda_kernels PRIVATE ${CMAKE_SOURCE_DIR})
  target_link_libraries(vistf_cuda_kernels PUBLIC CUDA::cudart)
  target_compile_options(vistf_cuda_kernels PRIVATE --fmad=false -Xcompiler=-ffp-contract=off)
  target_link_libraries(vistf_compute PUBLIC vistf_cuda_kernels)
  # Only the callers of the wrappers see the switch, so turning it over rebuilds little
  # (TARGET_DIRECTORY: vistf_compute is made in the root directory).
  set_property(SOURCE cluster/som.cpp cluster/som_online.cpp visibility/visibility.cpp TARGET_DIRECTORY vistf_compute APPEND PROPERTY COMPILE_DEFINITIONS VISTF_HAS_CUDA=1)
endif()
