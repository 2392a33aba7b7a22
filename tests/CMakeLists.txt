# GoogleTest under CTest. GPU tests run the real shaders on lavapipe, pinned through
# VK_DRIVER_FILES, with the validation layers on (tests/support/gpu_env.hpp).
find_package(GTest REQUIRED)
include(GoogleTest)

set(VISTF_LAVAPIPE_ICD /usr/share/vulkan/icd.d/lvp_icd.x86_64.json CACHE FILEPATH "lavapipe ICD manifest for tests")
set(VISTF_TEST_ENV "VK_DRIVER_FILES=${VISTF_LAVAPIPE_ICD}" "VK_ICD_FILENAMES=${VISTF_LAVAPIPE_ICD}")
# Sanitizer builds take their options and leak suppressions from sanitizers/sanitizer_defaults.cpp,
# compiled into each executable, so the CLI tests' child processes get them too.

set(VISTF_TEST_UNITY_BATCH 4 CACHE STRING "test files compiled as one translation unit")
function(vistf_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE vistf_core GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE VISTF_SOURCE_DIR="${CMAKE_SOURCE_DIR}" VISTF_BINARY_DIR="${CMAKE_BINARY_DIR}" VISTF_CLI="$<TARGET_FILE:vistf>")
  vistf_warnings(${name})
  gtest_discover_tests(${name} PROPERTIES ENVIRONMENT "${VISTF_TEST_ENV}" DISCOVERY_TIMEOUT 60)
  # GoogleTest, nlohmann-json and the engine's headers parsed once per batch of test files,
  # not once per file.
  set_target_properties(${name} PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE ${VISTF_TEST_UNITY_BATCH})
endfunction()

# glslang's reflection of RenderParams as the shaders see it: in raycast.comp's uniform block
# (std140) and visibility.comp's views buffer (std430); test_render_params_layout.cpp checks
# every field's offset against the C++ struct.
find_program(GLSLANG_VALIDATOR glslangValidator REQUIRED)
set(render_params_reflect ${CMAKE_CURRENT_BINARY_DIR}/render_params.reflect.txt)
add_custom_command(
  OUTPUT ${render_params_reflect}
  COMMAND ${GLSLANG_VALIDATOR} --target-env vulkan1.2 -q --reflect-all-block-variables -I${CMAKE_SOURCE_DIR}/shaders/common
          ${CMAKE_SOURCE_DIR}/shaders/raycast.comp > ${render_params_reflect}
  COMMAND ${GLSLANG_VALIDATOR} --target-env vulkan1.2 -q --reflect-all-block-variables --reflect-separate-buffers
          -I${CMAKE_SOURCE_DIR}/shaders/common ${CMAKE_SOURCE_DIR}/shaders/visibility.comp >> ${render_params_reflect}
  DEPENDS ${CMAKE_SOURCE_DIR}/shaders/raycast.comp ${CMAKE_SOURCE_DIR}/shaders/visibility.comp
          ${CMAKE_SOURCE_DIR}/shaders/common/render_params.glsl
  COMMENT "glslang reflection of RenderParams")
add_custom_target(render_params_reflection DEPENDS ${render_params_reflect})

vistf_test(unit_tests
  unit/test_render_params_layout.cpp
  unit/test_exposure.cpp
  unit/test_text.cpp
  unit/test_map_io.cpp
  unit/test_readers_corpus.cpp
  unit/test_no_data.cpp
  unit/test_tf_widgets.cpp
  unit/test_shared_data.cpp
  unit/test_dicom.cpp
  unit/test_dicomdir.cpp
  unit/test_volume_math.cpp
  unit/test_ncut.cpp
  unit/test_ncut_solvers.cpp
  unit/test_autotf_core.cpp
  unit/test_opacity_level.cpp
  unit/test_color_tf.cpp
  unit/test_attention_metrics.cpp
  unit/test_gaze_files.cpp
  unit/test_itti_koch.cpp
  unit/test_aoi.cpp
  unit/test_attention_analysis.cpp
  unit/test_labels.cpp
  unit/test_cluster.cpp
  unit/test_som_online_host.cpp
  unit/test_rules.cpp
  unit/test_presets.cpp
  unit/test_view_frame.cpp
  unit/test_tf_interop.cpp
  unit/test_plot.cpp
  unit/test_parrec_minc.cpp
  unit/test_volume_origin.cpp
  unit/test_child_process.cpp
)
# Their helpers' names would meet other files' in a unity batch.
set_source_files_properties(unit/test_parrec_minc.cpp unit/test_volume_origin.cpp PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
add_dependencies(unit_tests render_params_reflection)
target_compile_definitions(unit_tests PRIVATE VISTF_RENDER_PARAMS_REFLECTION="${render_params_reflect}")
vistf_test(gpu_tests
  gpu/test_context.cpp
  gpu/test_igm_histogram.cpp
  gpu/test_sequence.cpp
  gpu/test_raycast.cpp
  gpu/test_raycast_analytic.cpp
  gpu/test_golden.cpp
  gpu/test_preset_anatomy.cpp
  gpu/test_visibility.cpp
  gpu/test_no_data_kernels.cpp
  gpu/test_autotf_real.cpp
  gpu/test_autotf_pipeline.cpp
  gpu/test_cluster_kernels.cpp
  gpu/test_rule_kernels.cpp
  gpu/test_cluster_visibility.cpp
  gpu/test_smooth_labels.cpp
)
target_precompile_headers(gpu_tests PRIVATE <vulkan/vulkan_raii.hpp>)
# The GPU suite again with the discrete-GPU memory paths (staging for all device data), so a
# missing barrier there fails under synchronization validation on lavapipe too.
# The runs on real volumes (auto-TF convergence, the prior's effect, the kernels and goldens on
# ../shared data) stay out of this second pass: they take the same memory paths as the phantom
# and pipeline tests in it, only on more data.
gtest_discover_tests(gpu_tests TEST_PREFIX "discrete_memory." TEST_FILTER "-*AutoTfConvergesOnEveryRealVolume:*AutoTfPriorMovesVisibilityTowardsItsIntensity:*OnRealData:*GoldenImagesOfRealData"
                     PROPERTIES ENVIRONMENT "${VISTF_TEST_ENV};VISTF_MEMORY=discrete" DISCOVERY_TIMEOUT 60)
vistf_test(cli_tests cli/test_stderr_progress.cpp ${CMAKE_SOURCE_DIR}/ui/cli/stderr_progress.cpp cli/test_cli.cpp cli/test_cli_readme.cpp cli/test_cli_outputs.cpp cli/test_cli_render.cpp cli/test_cli_ncut.cpp cli/test_cli_attention.cpp cli/test_cli_cluster.cpp cli/test_cli_rules.cpp cli/test_cli_no_data.cpp cli/test_cli_tf.cpp cli/test_cli_parrec_minc.cpp cli/test_cli_dicomdir.cpp cli/test_cli_backend.cpp)
add_dependencies(cli_tests vistf)

# The CUDA kernels' per-thread bodies on the CPU against the C++ references (tests/cuda), in
# every build: they need no nvcc. The launch wrappers' tests only with VISTF_CUDA; without an
# NVIDIA GPU they skip.
vistf_test(cuda_twin_tests cuda/test_som_twins.cpp cuda/test_replay_twin.cpp)
if(VISTF_CUDA)
  vistf_test(cuda_tests cuda/test_cuda_kernels.cpp)
endif()

# The viewer: its window-free logic, and scripts run under Xvfb (tests/viewer/test_viewer_scripts.cpp).
vistf_test(viewer_tests viewer/test_viewer_logic.cpp viewer/test_viewer_scene.cpp viewer/test_viewer_scripts.cpp viewer/test_viewer_export.cpp viewer/test_viewer_unattended.cpp viewer/test_viewer_layout.cpp
           viewer/test_viewer_clustering.cpp)
target_link_libraries(viewer_tests PRIVATE vistf_viewer_logic)
target_compile_definitions(viewer_tests PRIVATE VISTF_VIEWER="$<TARGET_FILE:vistf-viewer>")
add_dependencies(viewer_tests vistf-viewer)

if(VISTF_SANITIZE)
  # Test code does no heavy work of its own (the library it calls stays at -O1, and the CLI
  # and viewer suites run the binaries), so in the sanitizer build it compiles at -O0: a fifth
  # less time, where CI has 30 minutes. (Precompiled gtest/json headers made CI's build slower.)
  foreach(t unit_tests gpu_tests cli_tests viewer_tests cuda_twin_tests)
    target_compile_options(${t} PRIVATE -O0)
  endforeach()
endif()

# libFuzzer targets need clang; build them as a sub-project and run each for a short time.
if(VISTF_BUILD_FUZZERS)
  find_program(CLANGXX clang++)
  if(CLANGXX)
    include(ExternalProject)
    ExternalProject_Add(vistf_fuzzers
      SOURCE_DIR ${CMAKE_CURRENT_SOURCE_DIR}/fuzz
      BINARY_DIR ${CMAKE_BINARY_DIR}/fuzz
      CMAKE_ARGS -DCMAKE_CXX_COMPILER=${CLANGXX} -DCMAKE_BUILD_TYPE=RelWithDebInfo -DVISTF_ROOT=${CMAKE_SOURCE_DIR}
                 -DCMAKE_CXX_FLAGS=-Wno-unused-command-line-argument
      INSTALL_COMMAND ""
      BUILD_ALWAYS ON)
    # 4 s each keeps CI within its 30 minutes; RELIABILITY.md records longer campaigns.
    set(VISTF_FUZZ_SECONDS 4 CACHE STRING "seconds each fuzzer runs in the test suite")
    set(seeds ${CMAKE_CURRENT_SOURCE_DIR}/corpus)
    set(exts_nifti .nii .nii.gz .hdr)
    set(exts_mgh .mgh .mgz)
    set(exts_nrrd .nrrd .nhdr)
    set(exts_metaimage .mha .mhd)
    set(exts_vti .vti)
    set(exts_slc .slc)
    set(exts_dicom .dcm .nii)
    set(exts_map .npy .csv)
    set(exts_gaze .asc .csv)
    set(exts_aoi .json)
    set(exts_session .session)
    set(exts_rules .rules)
    set(exts_slicer_vp .vp)
    set(exts_tf_xml .xml)
    set(exts_tf_json .json)
    set(exts_parrec .PAR .par)
    set(exts_minc1 .mnc)
    set(exts_minc2 .mnc)
    set(exts_dicomdir .dcmdir DICOMDIR)
    set(exts_importance .importance)
    foreach(format nifti mgh nrrd metaimage vti slc dicom map gaze aoi session rules slicer_vp tf_xml tf_json parrec minc1 minc2 dicomdir importance)
      add_test(NAME fuzz_${format}
               COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/run_fuzzer.sh ${CMAKE_BINARY_DIR}/fuzz/fuzz_${format}
                       ${VISTF_FUZZ_SECONDS} ${seeds} ${exts_${format}})
      set_tests_properties(fuzz_${format} PROPERTIES TIMEOUT 120 LABELS fuzz)
    endforeach()
  elseif(DEFINED ENV{CI})
    message(FATAL_ERROR "clang++ not found: the fuzz tests need it (apt-get install clang libclang-rt-14-dev)")
  else()
    message(WARNING "clang++ not found: libFuzzer targets are not built and their tests do not run")
  endif()
endif()

# The Python module (ui/python), by pytest (Debian's python3-pytest): one test per file, so that
# ctest -j runs them side by side. Validation layers on; a message fails the test (conftest.py).
if(TARGET vistf_python)
  file(GLOB python_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/python/test_*.py)
  # pytest makes --basetemp's folder but not its parent.
  file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/python_tmp)
  foreach(file ${python_tests})
    get_filename_component(name ${file} NAME_WE)
    add_test(NAME python_${name}
             COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider --basetemp=${CMAKE_CURRENT_BINARY_DIR}/python_tmp/${name} ${file}
             WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/python)
    set_tests_properties(python_${name} PROPERTIES TIMEOUT 600 LABELS python
                         ENVIRONMENT "${VISTF_TEST_ENV};VISTF_VALIDATION=1;PYTHONPATH=${CMAKE_BINARY_DIR}/python;VISTF_CLI=$<TARGET_FILE:vistf>")
  endforeach()
  # A client and a LocalCluster of two worker processes.
  if(TEST python_test_cohort)
    set_tests_properties(python_test_cohort PROPERTIES PROCESSORS 2)
  endif()
endif()

# The build's layers, checked on the sources (cmake/CheckLayers.cmake says what is checked).
add_test(NAME layering
         COMMAND ${CMAKE_COMMAND} -DROOT=${CMAKE_SOURCE_DIR} -DCXX=${CMAKE_CXX_COMPILER}
                 "-DINCLUDES=$<TARGET_PROPERTY:vistf_engine,INCLUDE_DIRECTORIES>" -P ${CMAKE_SOURCE_DIR}/cmake/CheckLayers.cmake)

# vistf's exported TFs (tf export --to vtk, --to slicer-vp) rendered by the real VTK beside
# vistf (tests/interop/vtk_agreement.py): Debian's python3-vtk9 under xvfb-run (Mesa
# llvmpipe). Exit 77, a skip, without vtk or the shared CT; about 15 s on 2 cores.
set(VISTF_VTK_PYTHON /usr/bin/python3 CACHE FILEPATH "a Python with vtk (python3-vtk9) and numpy, for the VTK interop test")
find_program(XVFB_RUN xvfb-run)
if(XVFB_RUN)
  # Its display is searched from 5000: the viewer's tests take 100..4099 (viewer_runner.hpp),
  # and two xvfb-run -a searching from the same number can pick the same display.
  add_test(NAME interop_vtk_agreement
           COMMAND ${XVFB_RUN} -a -n 5000 ${VISTF_VTK_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/interop/vtk_agreement.py
                   --vistf $<TARGET_FILE:vistf>
                   --volume ${CMAKE_SOURCE_DIR}/../shared/data/ct/totalseg/example_ct_sm.nii.gz
                   --workdir ${CMAKE_CURRENT_BINARY_DIR}/interop_vtk --json ${CMAKE_CURRENT_BINARY_DIR}/interop_vtk/figures.json --png)
  set_tests_properties(interop_vtk_agreement PROPERTIES SKIP_RETURN_CODE 77 ENVIRONMENT "${VISTF_TEST_ENV}" TIMEOUT 90 LABELS interop)
else()
  message(STATUS "xvfb-run not found: interop_vtk_agreement (VTK beside vistf) is not registered")
endif()
