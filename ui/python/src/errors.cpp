#include "ui/python/src/errors.hpp"

#include <algorithm>

#include <vulkan/vulkan_raii.hpp>

#include "engine/util/errors.hpp"
#include "engine/util/progress.hpp"

namespace py = pybind11;

namespace vistf::python {

std::string keyword_name(const std::string& library_name) {
    if (library_name.find(' ') != std::string::npos) return library_name;  // an argument in words
    std::string s = library_name;
    std::replace(s.begin(), s.end(), '-', '_');
    return s;
}

void register_errors(py::module_& m) {
    // Subclasses, so that `except OSError` and `except RuntimeError` catch them as users expect.
    static py::exception<InputError> input_error(m, "InputError", PyExc_OSError);
    static py::exception<DeviceError> device_error(m, "DeviceError", PyExc_RuntimeError);
    py::register_exception_translator([](std::exception_ptr p) {
        if (!p) return;
        try {
            std::rethrow_exception(p);
        } catch (const InvalidParameter& e) {
            const std::string name = keyword_name(e.name());
            PyErr_SetString(PyExc_ValueError, (name + " must be in " + e.range() + ", got " + e.value()).c_str());
        } catch (const OptionError& e) {
            PyErr_SetString(PyExc_ValueError, e.python_words().c_str());
        } catch (const UsageError& e) {
            PyErr_SetString(PyExc_ValueError, e.what());
        } catch (const OptionInputError& e) {
            PyErr_SetString(input_error.ptr(), e.python_words().c_str());
        } catch (const InputError& e) {
            PyErr_SetString(input_error.ptr(), e.what());
        } catch (const DeviceError& e) {
            PyErr_SetString(device_error.ptr(), e.what());
        } catch (const OutputError& e) {
            PyErr_SetString(PyExc_OSError, e.what());
        } catch (const Cancelled& e) {
            PyErr_SetString(PyExc_KeyboardInterrupt, e.what());
        } catch (const Error& e) {
            PyErr_SetString(PyExc_RuntimeError, e.what());
        } catch (const vk::SystemError& e) {
            PyErr_SetString(device_error.ptr(), (std::string("Vulkan error: ") + e.what()).c_str());
        }
        // Anything else (std::bad_alloc, std::exception) falls through to pybind11's own
        // translation: MemoryError, RuntimeError.
    });
}

}  // namespace vistf::python
