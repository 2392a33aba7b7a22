# The Python module `vistf` (pybind11, Debian's pybind11-dev): a front end over the same
# pipeline calls below ui/ as the CLI and the viewer. The extension `_vistf` and the package's
# Python files (ui/python/vistf/) land together in BUILD/python/vistf/, so that
# `PYTHONPATH=build/python python3 -c "import vistf"` works after set-up.
#
# Built for Debian's /usr/bin/python3, the Python that python3-numpy, -nibabel and -dask are
# installed for (another python3 first on PATH, such as pyenv's, has none of them).
set(Python_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "the Python the vistf module is built for")
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 2.10 CONFIG)
if(NOT pybind11_FOUND)
  if(DEFINED ENV{CI})
    message(FATAL_ERROR "pybind11 not found: the Python module needs it (apt-get install pybind11-dev python3-dev)")
  endif()
  message(WARNING "pybind11 not found (apt-get install pybind11-dev): the Python module is not built")
  return()
endif()

set(VISTF_PYTHON_DIR ${CMAKE_BINARY_DIR}/python/vistf)
pybind11_add_module(_vistf
  src/module.cpp
  src/session.cpp
  src/errors.cpp
  src/python_progress.cpp
  src/arrays.cpp
  src/bind_volume.cpp
  src/bind_tf.cpp
  src/bind_auto_tf.cpp
  src/bind_render.cpp
  src/options.cpp
  src/method_args.cpp
  src/bind_cluster.cpp
  src/bind_structures.cpp
  src/bind_rules.cpp
  src/bind_rules_apply.cpp
  src/bind_ncut.cpp
  src/bind_attention.cpp
  src/bind_attention_rank.cpp
  src/bind_attention_score.cpp
  src/bind_tf_export.cpp
)
target_link_libraries(_vistf PRIVATE vistf_core)
vistf_warnings(_vistf)
set_target_properties(_vistf PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${VISTF_PYTHON_DIR})

# The package's own Python files, copied beside the extension whenever one changes.
file(GLOB_RECURSE python_sources CONFIGURE_DEPENDS RELATIVE ${CMAKE_CURRENT_SOURCE_DIR}/vistf ${CMAKE_CURRENT_SOURCE_DIR}/vistf/*.py)
set(copied)
foreach(f ${python_sources})
  add_custom_command(OUTPUT ${VISTF_PYTHON_DIR}/${f}
                     COMMAND ${CMAKE_COMMAND} -E copy_if_different ${CMAKE_CURRENT_SOURCE_DIR}/vistf/${f} ${VISTF_PYTHON_DIR}/${f}
                     DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/vistf/${f})
  list(APPEND copied ${VISTF_PYTHON_DIR}/${f})
endforeach()
add_custom_target(vistf_python ALL DEPENDS _vistf ${copied})
