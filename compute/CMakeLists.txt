# The methods: each GPU kernel beside its plain C++ reference.
target_sources(vistf_core PRIVATE
  histogram/volume_histogram.cpp
  histogram/igm_histogram.cpp
  ncut/ncut.cpp
  visibility/visibility.cpp
  autotf/target.cpp
  autotf/optimize.cpp
  autotf/color_tf.cpp
  ncut/ncut_discretize.cpp
)
