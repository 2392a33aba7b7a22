# Readers and writers of other tools' transfer functions, relative to the repository root.
# Shared by vistf_engine and the libFuzzer sub-build (tests/fuzz).
set(VISTF_TF_INTEROP_SOURCES
  engine/tf/interop/separable_tf.cpp
  engine/tf/interop/slicer_files.cpp
  engine/tf/interop/paraview_preset.cpp
  engine/tf/interop/niivue_colormap.cpp
)
