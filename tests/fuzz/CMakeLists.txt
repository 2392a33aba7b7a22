# libFuzzer targets for every volume parser, built with clang, ASan and UBSan. This is a
# separate CMake project, configured and built by the main build (tests/CMakeLists.txt)
# because the main build may use another compiler. Run by CTest for a bounded time.
cmake_minimum_required(VERSION 3.25)
project(vistf_fuzz C CXX)  # C: FindHDF5 probes the library with a C program
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(ZLIB REQUIRED)
find_package(GDCM REQUIRED)
find_package(HDF5 REQUIRED COMPONENTS C)  # MINC 2

include(${VISTF_ROOT}/engine/io/sources.cmake)
list(TRANSFORM VISTF_IO_SOURCES PREPEND ${VISTF_ROOT}/)
set(SAN -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)

add_library(vistf_io_fuzz STATIC ${VISTF_IO_SOURCES})
target_include_directories(vistf_io_fuzz PUBLIC ${VISTF_ROOT})
target_compile_options(vistf_io_fuzz PUBLIC ${SAN} -fsanitize=fuzzer-no-link)
target_link_options(vistf_io_fuzz PUBLIC ${SAN})
find_library(STB_LIBRARY stb REQUIRED)
find_path(STB_INCLUDE_DIR stb_image.h PATH_SUFFIXES stb REQUIRED)
target_include_directories(vistf_io_fuzz SYSTEM PUBLIC ${STB_INCLUDE_DIR})
target_link_libraries(vistf_io_fuzz PUBLIC ZLIB::ZLIB gdcmMSFF HDF5::HDF5 ${STB_LIBRARY})

# The AOI parser (host code of compute/attention; nlohmann-json is header-only).
find_package(nlohmann_json REQUIRED)
add_library(vistf_aoi_fuzz STATIC ${VISTF_ROOT}/compute/attention/aoi.cpp ${VISTF_ROOT}/compute/attention/map.cpp)
target_link_libraries(vistf_aoi_fuzz PUBLIC vistf_io_fuzz nlohmann_json::nlohmann_json)

# The clustering session parser (host code of compute/cluster; its headers name Vulkan and
# Eigen types, which it does not call).
find_package(Eigen3 REQUIRED)
add_library(vistf_session_fuzz STATIC ${VISTF_ROOT}/compute/cluster/session.cpp ${VISTF_ROOT}/compute/cluster/feature_params.cpp)
target_link_libraries(vistf_session_fuzz PUBLIC vistf_io_fuzz nlohmann_json::nlohmann_json Eigen3::Eigen)

# The rule-template parser (host code of compute/rules).
add_library(vistf_rules_fuzz STATIC ${VISTF_ROOT}/compute/rules/rule_template.cpp ${VISTF_ROOT}/compute/rules/rule_params.cpp ${VISTF_ROOT}/compute/rules/rules.cpp)
target_link_libraries(vistf_rules_fuzz PUBLIC vistf_io_fuzz nlohmann_json::nlohmann_json)

# The overview's importance weights (--importance FILE).
add_library(vistf_importance_fuzz STATIC ${VISTF_ROOT}/compute/cluster/importance_file.cpp)
target_link_libraries(vistf_importance_fuzz PUBLIC vistf_io_fuzz nlohmann_json::nlohmann_json)

# Other tools' transfer-function files (engine/tf/interop): text and JSON only.
include(${VISTF_ROOT}/engine/tf/interop/sources.cmake)
list(TRANSFORM VISTF_TF_INTEROP_SOURCES PREPEND ${VISTF_ROOT}/)
add_library(vistf_tf_fuzz STATIC ${VISTF_TF_INTEROP_SOURCES})
target_link_libraries(vistf_tf_fuzz PUBLIC vistf_io_fuzz nlohmann_json::nlohmann_json)

foreach(format nifti mgh nrrd metaimage vti slc dicom map gaze aoi session rules slicer_vp tf_xml tf_json parrec minc1 minc2 dicomdir importance)
  add_executable(fuzz_${format} fuzz_${format}.cpp)
  target_link_libraries(fuzz_${format} PRIVATE vistf_io_fuzz vistf_aoi_fuzz vistf_session_fuzz vistf_rules_fuzz vistf_tf_fuzz vistf_importance_fuzz)
  target_link_options(fuzz_${format} PRIVATE -fsanitize=fuzzer)
endforeach()
# The DICOMDIR target copies the corpus disc's series beside each input (fuzz_dicomdir.cpp).
target_compile_definitions(fuzz_dicomdir PRIVATE VISTF_CORPUS="${VISTF_ROOT}/tests/corpus")
