# Benchmarks (not tests): run bench/run_render_bench.sh; results go in BENCHMARKS.md.
add_executable(render_bench render_bench.cpp)
target_link_libraries(render_bench PRIVATE vistf_core)
vistf_warnings(render_bench)
set_target_properties(render_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)

add_executable(attention_bench attention_bench.cpp)
target_link_libraries(attention_bench PRIVATE vistf_core)
vistf_warnings(attention_bench)
set_target_properties(attention_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)

add_executable(visibility_bench visibility_bench.cpp)
target_link_libraries(visibility_bench PRIVATE vistf_core)
vistf_warnings(visibility_bench)
set_target_properties(visibility_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)

add_executable(legibility_bench legibility_bench.cpp)
target_link_libraries(legibility_bench PRIVATE vistf_core)
vistf_warnings(legibility_bench)
set_target_properties(legibility_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)

add_executable(ray_budget_bench ray_budget_bench.cpp)
target_link_libraries(ray_budget_bench PRIVATE vistf_core)
vistf_warnings(ray_budget_bench)
set_target_properties(ray_budget_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)
