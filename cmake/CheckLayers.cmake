# The layering rule, checked as a test (tests/CMakeLists.txt: `layering`):
#   engine/ includes nothing from compute/ or ui/; compute/ nothing from ui/;
#   the host-only numerics (Newton, JS, targets, colours, normalized cut, attention, the rule GA
#   and refinement) reach no
#   Vulkan header, even through other headers (the compiler's own dependency list is read).
# cmake -DROOT=<repo> -DCXX=<compiler> "-DINCLUDES=<dirs>" -P CheckLayers.cmake
set(failures "")
foreach(layer engine compute)
  file(GLOB_RECURSE sources ${ROOT}/${layer}/*.hpp ${ROOT}/${layer}/*.cpp)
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
list(LENGTH host_only n)
if(failures)
  message(FATAL_ERROR "layering violations:\n${failures}")
endif()
message(STATUS "layering: engine -> compute -> ui respected; ${n} host-only sources reach no Vulkan header")
