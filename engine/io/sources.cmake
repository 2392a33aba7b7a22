# Volume I/O sources, relative to the repository root. Shared by vistf_core and by the
# libFuzzer sub-build (tests/fuzz), which compiles them with clang and sanitizers.
set(VISTF_IO_SOURCES
  engine/util/text.cpp
  engine/util/progress.cpp
  engine/util/atomic_file.cpp
  engine/volume/scalar_type.cpp
  engine/volume/volume.cpp
  engine/volume/patient_axes.cpp
  engine/volume/no_data.cpp
  engine/io/bytes.cpp
  engine/io/payload.cpp
  engine/io/nifti_reader.cpp
  engine/io/nifti_writer.cpp
  engine/io/nrrd_reader.cpp
  engine/io/metaimage_reader.cpp
  engine/io/vti_reader.cpp
  engine/io/slc_reader.cpp
  engine/io/mgh_reader.cpp
  engine/io/dicom_reader.cpp
  engine/io/volume_reader.cpp
  engine/io/map_io.cpp
  engine/io/eyelink_asc.cpp
  engine/io/fixation_csv.cpp
  engine/io/gaze_file.cpp
)
