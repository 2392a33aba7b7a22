# Benchmarks (not tests): each has a bench/run_*.sh or a usage line; results go in BENCHMARKS.md.
# Outside `all`: the run_*.sh scripts build the target they run (cmake --build build --target X).
function(vistf_bench name)
  add_executable(${name} EXCLUDE_FROM_ALL ${name}.cpp)
  target_link_libraries(${name} PRIVATE vistf_core)
  vistf_warnings(${name})
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)
endfunction()

foreach(bench render_bench attention_bench visibility_bench legibility_bench ray_budget_bench cluster_bench rules_bench series_scaling_bench)
  vistf_bench(${bench})
endforeach()
