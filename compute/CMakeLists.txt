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
  histogram/igm_histogram.cpp
  ncut/ncut.cpp
  visibility/visibility.cpp
  visibility/visibility_bins.cpp
  autotf/target.cpp
  autotf/optimize.cpp
  autotf/color_tf.cpp
  autotf/auto_tf.cpp
  autotf/diagnostics.cpp
  ncut/ncut_discretize.cpp
)
