#pragma once
// Keyword arguments that take a word or a number, as the CLI's options do ("auto" or a gain,
// "all6" or a count); each throws ValueError naming the keyword.
#include <string>

#include <pybind11/pybind11.h>

namespace vistf::python {

/// "all6" -> 6, or an int (checked by the library's validate()).
int views_argument(const pybind11::object& views);
/// "auto" -> `automatic`, or a number in [lo, hi].
double auto_or_number(const pybind11::object& value, const char* keyword, double automatic, double lo, double hi);

}  // namespace vistf::python
