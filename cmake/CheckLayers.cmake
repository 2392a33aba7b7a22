# The layering rule, checked as a test (tests/CMakeLists.txt: `layering`):
#   engine/ includes nothing from compute/ or ui/; compute/ nothing from ui/;
#   the host-only numerics (Newton, JS, targets, colours, normalized cut, attention, the rule GA
#   and refinement) reach no
#   Vulkan header, even through other headers (the compiler's own dependency list is read);
#   the CUDA kernels' per-thread bodies (compute/**/*_body.hpp), which nvcc and the host
#   compiler both build, reach neither a Vulkan nor a CUDA header; and only CUDA sources
#   (*.cu, *.cuh) and the engine's device probe and match (engine/gpu/backend.cpp,
#   cuda_device.cpp) include CUDA's
#   headers, so that a build without the toolkit compiles everything else.
# cmake -DROOT=<repo> -DCXX=<compiler> "-DINCLUDES=<dirs>" -P CheckLayers.cmake
set(failures "")
foreach(layer engine compute)
  file(GLOB_RECURSE sources ${ROOT}/${layer}/*.hpp ${ROOT}/${layer}/*.cpp ${ROOT}/${layer}/*.cu ${ROOT}/${layer}/*.cuh)
  foreach(f IN LISTS sources)
    file(STRINGS ${f} includes REGEX "^[ \t]*#[ \t]*include[ \t]+\"(compute|ui)/")
    foreach(line IN LISTS includes)
      if(layer STREQUAL "engine" OR line MATCHES "\"ui/")
        file(RELATIVE_PATH rel ${ROOT} ${f})
        string(APPEND failures "  ${rel}: ${line} (wrong way: ${layer}/ must not depend on it)\n")
      endif()
    endforeach()
  endforeach()
endforeach()

file(GLOB host_only
  ${ROOT}/compute/autotf/optimize.cpp ${ROOT}/compute/autotf/target.cpp ${ROOT}/compute/autotf/color_tf.cpp
  ${ROOT}/compute/visibility/visibility_bins.cpp ${ROOT}/compute/ncut/*.cpp ${ROOT}/compute/attention/*.cpp
  ${ROOT}/compute/rules/rule_params.cpp ${ROOT}/compute/rules/rules.cpp ${ROOT}/compute/rules/rule_ga.cpp ${ROOT}/compute/rules/refinement.cpp
  ${ROOT}/compute/rules/interval_baseline.cpp ${ROOT}/compute/rules/rule_template.cpp ${ROOT}/compute/rules/slice_labels.cpp)
set(flags -std=c++20 -M)  # -M, not -MM: Vulkan's headers are system headers
foreach(dir IN LISTS INCLUDES)
  list(APPEND flags -I${dir})
endforeach()
foreach(f IN LISTS host_only)
  execute_process(COMMAND ${CXX} ${flags} ${f} OUTPUT_VARIABLE deps ERROR_VARIABLE err RESULT_VARIABLE rc)
  file(RELATIVE_PATH rel ${ROOT} ${f})
  if(NOT rc EQUAL 0)
    string(APPEND failures "  ${rel}: cannot list its includes: ${err}\n")
  elseif(deps MATCHES "vulkan/")
    string(REGEX MATCH "[^ \\\\\n]*vulkan/[^ \\\\\n]*" what "${deps}")
    string(APPEND failures "  ${rel}: host-only code reaches ${what}\n")
  endif()
endforeach()
# The per-thread bodies, as headers on their own.
file(GLOB_RECURSE bodies ${ROOT}/compute/*_body.hpp)
foreach(f IN LISTS bodies)
  execute_process(COMMAND ${CXX} ${flags} -x c++ ${f} OUTPUT_VARIABLE deps ERROR_VARIABLE err RESULT_VARIABLE rc)
  file(RELATIVE_PATH rel ${ROOT} ${f})
  if(NOT rc EQUAL 0)
    string(APPEND failures "  ${rel}: cannot list its includes: ${err}\n")
  elseif(deps MATCHES "vulkan/|cuda_runtime|cooperative_groups")
    string(REGEX MATCH "[^ \\\\\n]*(vulkan/|cuda_runtime|cooperative_groups)[^ \\\\\n]*" what "${deps}")
    string(APPEND failures "  ${rel}: a kernel body (nvcc and the host compiler) reaches ${what}\n")
  endif()
endforeach()
# CUDA's headers: only in CUDA sources, the device probe and the device match.
file(GLOB_RECURSE all_sources ${ROOT}/engine/*.hpp ${ROOT}/engine/*.cpp ${ROOT}/compute/*.hpp ${ROOT}/compute/*.cpp ${ROOT}/ui/*.hpp ${ROOT}/ui/*.cpp
     ${ROOT}/tests/*.hpp ${ROOT}/tests/*.cpp)
foreach(f IN LISTS all_sources)
  file(RELATIVE_PATH rel ${ROOT} ${f})
  if(rel STREQUAL "engine/gpu/backend.cpp" OR rel STREQUAL "engine/gpu/cuda_device.cpp")
    continue()
  endif()
  file(STRINGS ${f} includes REGEX "^[ \t]*#[ \t]*include[ \t]+<(cuda|cuda_runtime|cuda_runtime_api|cooperative_groups)[.>/]")
  foreach(line IN LISTS includes)
    string(APPEND failures "  ${rel}: ${line} (CUDA headers belong in *.cu / *.cuh, engine/gpu/backend.cpp or cuda_device.cpp)\n")
  endforeach()
endforeach()
list(LENGTH host_only n)
list(LENGTH bodies nb)
if(failures)
  message(FATAL_ERROR "layering violations:\n${failures}")
endif()
message(STATUS "layering: engine -> compute -> ui respected; ${n} host-only sources reach no Vulkan header; ${nb} kernel bodies reach neither Vulkan nor CUDA")
