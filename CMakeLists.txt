cmake_minimum_required(VERSION 3.25)
project(vistf VERSION 0.1.0 LANGUAGES C CXX)

# Importance-driven transfer-function design for medical volume visualization.
# One core (engine + compute + embedded shaders) linked by the CLI, the viewer and the
# tests. Dependencies run one way: shaders <- engine <- compute <- ui/tests.

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
# The Python module (ui/python) links the static core into a shared object.
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(VISTF_BUILD_TESTS "Build the GoogleTest suite" ON)
# The fuzzers are CI's and a fuzzing campaign's (scripts/setup.sh --fuzz), not a user's set-up:
# off, they leave a minute and a half of a 2-core build out.
option(VISTF_BUILD_FUZZERS "Build libFuzzer targets with clang (separate sub-build) and run them as tests" OFF)
# vistf is built from source on the machine that runs it; the host-side numerics (Lanczos,
# Newton, SVDs) are 1.5-2x faster with the CPU's full vector width. Turn off for a
# portable binary.
option(VISTF_NATIVE "Compile for this machine's CPU (-march=native)" ON)
# AddressSanitizer + UBSan on everything this build compiles (library, CLI, tests); CI runs
# the whole suite this way. UB aborts (no recovery) so a test cannot pass over it.
option(VISTF_SANITIZE "Build with -fsanitize=address,undefined" OFF)
if(VISTF_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
  # -O1 -g1 after the build type's flags: the level ASan recommends, with line tables for its
  # stack traces. Eigen- and Spectra-heavy files compile 2.7x faster than at -O2 -g, which keeps
  # CI (2 cores, 30 minutes) within its time.
  add_compile_options(-O1 -g1)
endif()
# The benchmarks are configured but built only when asked for (each bench/run_*.sh builds its
# own target), so that a plain `cmake --build` leaves them out.
option(VISTF_BUILD_BENCH "Configure the benchmarks (bench/), built on demand" ON)

# The optional CUDA fast path for NVIDIA GPUs (issue 37): on by default where CMake finds a
# CUDA toolkit. Off, the build and every behaviour are as without it. The kernels' per-thread
# bodies are headers the host compiler builds too, so their twin tests run in every build.
# Sanitizer builds leave CUDA out: -fsanitize is a host-compiler flag that nvcc does not take,
# and ASan does not see inside cudart.
include(CheckLanguage)
# NVIDIA's default install, which CMake does not search unless it is on PATH.
if(NOT DEFINED CMAKE_CUDA_COMPILER AND NOT DEFINED ENV{CUDACXX} AND EXISTS /usr/local/cuda/bin/nvcc)
  set(ENV{CUDACXX} /usr/local/cuda/bin/nvcc)
endif()
check_language(CUDA)
if(CMAKE_CUDA_COMPILER AND NOT VISTF_SANITIZE)
  set(vistf_cuda_default ON)
else()
  set(vistf_cuda_default OFF)
endif()
option(VISTF_CUDA "Build the CUDA kernels and link cudart (needs nvcc)" ${vistf_cuda_default})
if(VISTF_CUDA AND VISTF_SANITIZE)
  message(STATUS "VISTF_SANITIZE: VISTF_CUDA turned off (nvcc takes no -fsanitize)")
  set(VISTF_CUDA OFF CACHE BOOL "Build the CUDA kernels and link cudart (needs nvcc)" FORCE)
endif()
if(VISTF_CUDA)
  if(NOT CMAKE_CUDA_COMPILER)
    message(FATAL_ERROR "VISTF_CUDA=ON but no CUDA compiler was found (set CMAKE_CUDA_COMPILER or turn VISTF_CUDA off)")
  endif()
  # The H100/H200 the project targets (sm_90, with PTX that newer GPUs compile on load).
  if(NOT DEFINED CMAKE_CUDA_ARCHITECTURES)
    set(CMAKE_CUDA_ARCHITECTURES 90)
  endif()
  # nvcc's host compiler stays its default (g++ 12 on Debian 12), even where C++ is built by
  # clang: the .cu files' host side only launches kernels, and both use libstdc++.
  enable_language(CUDA)
  find_package(CUDAToolkit REQUIRED)
  # CUDA sources take CXX_STANDARD (20) when they set none, and CMake 3.25 knows no nvcc flag
  # for C++20 (nvcc 12+ takes -std=c++20): give it the flag.
  if(NOT CMAKE_CUDA20_STANDARD_COMPILE_OPTION AND CMAKE_CUDA_COMPILER_VERSION VERSION_GREATER_EQUAL 12.0)
    set(CMAKE_CUDA20_STANDARD_COMPILE_OPTION -std=c++20)
    set(CMAKE_CUDA20_EXTENSION_COMPILE_OPTION -std=c++20)
  endif()
endif()

find_package(Vulkan REQUIRED)
find_package(ZLIB REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(GDCM REQUIRED)
# MINC 2 volumes are HDF5 files (engine/io/minc_reader.cpp); Debian's libhdf5-dev.
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(OpenMP REQUIRED)  # Eigen's dense products (normalized cut) on all cores
find_path(STB_INCLUDE_DIR stb_image_write.h PATH_SUFFIXES stb REQUIRED)
find_library(STB_LIBRARY stb REQUIRED)  # Debian's libstb-dev ships the implementations
find_program(GLSLC glslc REQUIRED)
find_path(SPECTRA_INCLUDE_DIR Spectra/SymEigsSolver.h REQUIRED)  # Debian libspectra-dev: Lanczos on Eigen

include(cmake/Warnings.cmake)
include(cmake/Shaders.cmake)

# The layers, each a library, so that the build enforces the direction of dependencies:
#   vistf_engine  (engine/ + the embedded SPIR-V of shaders/): Vulkan and data, no methods
#   vistf_compute (compute/): the thesis's methods and their pipelines, on top of the engine
#   vistf_core    (interface): what every front end links (the CLI, the viewer, tests, bench)
# tests/layering checks the includes (engine never includes compute/ or ui/, compute never
# ui/, and the host-only numerics never reach a Vulkan header).
add_library(vistf_engine STATIC)
target_include_directories(vistf_engine PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(vistf_engine PUBLIC Vulkan::Vulkan ZLIB::ZLIB nlohmann_json::nlohmann_json
                      Eigen3::Eigen gdcmMSFF HDF5::HDF5 ${STB_LIBRARY} OpenMP::OpenMP_CXX)
target_include_directories(vistf_engine SYSTEM PUBLIC ${STB_INCLUDE_DIR} ${SPECTRA_INCLUDE_DIR})
# Vulkan-Hpp: dynamic dispatch is not needed (we link the loader); keep exceptions on so an
# unexpected VkResult throws vk::SystemError naming the call.
target_compile_definitions(vistf_engine PUBLIC VULKAN_HPP_NO_CONSTRUCTORS VULKAN_HPP_NO_SPACESHIP_OPERATOR)
vistf_warnings(vistf_engine)
# Both for C++ only: nvcc rejects them; CUDA sources get theirs through -Xcompiler
# (compute/CMakeLists.txt).
if(VISTF_NATIVE AND CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  # PUBLIC: everything that shares Eigen types with the core must agree on vector width.
  target_compile_options(vistf_engine PUBLIC $<$<COMPILE_LANGUAGE:CXX>:-march=native>)
endif()
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  # The C++ references must do exactly the arithmetic the shaders do (`precise`: no fused
  # multiply-add). GCC contracts a * b + c into an FMA by default in C++ whenever the target
  # has one (-march=native does), which moved samples across bin edges on oblique rays.
  target_compile_options(vistf_engine PUBLIC $<$<COMPILE_LANGUAGE:CXX>:-ffp-contract=off>)
endif()

add_library(vistf_compute STATIC)
target_link_libraries(vistf_compute PUBLIC vistf_engine)
vistf_warnings(vistf_compute)

add_library(vistf_core INTERFACE)
target_link_libraries(vistf_core INTERFACE vistf_compute)
if(VISTF_SANITIZE)
  # Compiled into every executable that links the core (see the file for why).
  target_sources(vistf_core INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/tests/sanitizers/sanitizer_defaults.cpp)
endif()

include(shaders/shaders.cmake)
include(engine/tf/presets.cmake)
add_subdirectory(engine)
add_subdirectory(compute)
add_subdirectory(ui)
if(VISTF_BUILD_BENCH)
  add_subdirectory(bench)
endif()

if(VISTF_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
