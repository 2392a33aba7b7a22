#pragma once
// Arguments the method bindings share (cluster, structures, rules, ncut, attention, tf
// export): a volume given as a vistf.Volume or a path, a camera as the CLI's --view,
// --azimuth, --elevation, --up, --flip, --size, and 2-D maps and pictures as numpy arrays.
// Each throws ValueError naming the keyword for a wrong kind or shape.
#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include "compute/attention/image_files.hpp"
#include "compute/attention/map.hpp"
#include "engine/io/map_io.hpp"
#include "engine/render/camera.hpp"
#include "engine/tf/presets.hpp"
#include "engine/tf/transfer_function.hpp"
#include "engine/util/errors.hpp"
#include "engine/volume/volume.hpp"

namespace vistf::python {

/// True for a str or an os.PathLike.
bool is_path(const pybind11::handle& value);
/// os.fspath(value) as a string.
std::string path_string(const pybind11::handle& value);

/// A vistf.Volume as it is, or a path read as read_volume reads it (its warnings issued).
std::shared_ptr<Volume> volume_argument(const pybind11::object& value, const char* keyword);

/// `message` with the CLI's option names that the engine's parsers use (--tf, --tf-units, --up,
/// --flip) replaced by the keywords that carry them here (tf, tf_units, up, flip).
std::string keyword_words(const std::string& message);

/// Returns `parse()`, a call of the engine's parsers of the CLI's options (choose_tf,
/// parse_tf_units, parse_view_frame_options); a UsageError it throws is raised as ValueError
/// in the keywords' words (keyword_words).
template <class F>
decltype(auto) parse_keywords(F&& parse) {
    try {
        return std::forward<F>(parse)();
    } catch (const UsageError& e) {
        throw pybind11::value_error(keyword_words(e.what()));
    }
}

/// Two integers given as a sequence of two (tuple, list, array): ValueError "`keyword` must be
/// `form`, got ..." for anything else, in place of pybind11's TypeError that lists every
/// argument of the call.
std::array<std::int64_t, 2> int_pair_argument(const pybind11::handle& value, const char* keyword, const char* form);

/// --size WxH (16..8192 a side, as the CLI's).
std::array<std::uint32_t, 2> size_argument(const std::array<std::int64_t, 2>& size);
/// The same from a Python (width, height) (int_pair_argument).
std::array<std::uint32_t, 2> size_argument(const pybind11::handle& size);
/// --up / --flip resolved on `volume`'s axes; ValueError naming up or flip for a bad one.
ViewFrame view_frame_argument(const Volume& volume, const std::optional<std::string>& up, const std::vector<std::string>& flip);
/// --view V or --azimuth A --elevation E, and --up / --flip resolved on `volume`'s axes.
CameraSpec camera_argument(const std::optional<std::string>& view, double azimuth, double elevation, const std::optional<std::string>& up,
                           const std::vector<std::string>& flip, const Volume& volume);

/// A 2-D map: a numeric (height, width) array, or a path read as `vistf ncut` reads a MAP
/// (16-bit grey PNG, float CSV, 2-D .npy).
io::Map2D map_argument(const pybind11::object& value, const char* keyword);
/// A (height, width) float32 copy of `map`.
pybind11::array map_array(const io::Map2D& map);
/// (height, width) int32 labels.
pybind11::array label_array(int width, int height, const std::vector<int>& labels);
/// A width x height RGBA8 buffer as (height, width, 4) uint8.
pybind11::array rgba8_array(int width, int height, std::vector<std::uint8_t> rgba);

/// An attention map: a numeric (height, width) array, or a path read as grey in [0, 1]
/// (16-bit PNG value / 65535, 8-bit / 255, colour as the mean of its channels).
attention::Map attention_map_argument(const pybind11::object& value, const char* keyword);
/// A (height, width) float64 copy.
pybind11::array attention_map_array(const attention::Map& map);
/// A stimulus: a path (PNG, JPEG, ...) or a (height, width, 3 or 4) uint8 array (values / 255,
/// alpha ignored).
attention::RgbImage rgb_image_argument(const pybind11::object& value, const char* keyword);
/// (height, width, 4) uint8, as the CLI writes the picture (alpha 255).
pybind11::array rgb_image_array(const attention::RgbImage& image);

/// A TF file's path or a preset's name, as --tf takes it (choose_tf): OSError (InputError)
/// naming a path that is not there (a path-like object, or a string with a folder separator or
/// a TF file's extension), ValueError naming tf for a string that is neither.
TfChoice tf_choice(const pybind11::handle& path_or_name);

/// A TF argument as --tf takes it: a vistf.TransferFunction (taken as a TF file is), a TF
/// file's path or a preset name, fitted to `volume` by `units` ("auto", "hu", "range"; ValueError naming tf_units
/// otherwise), with the CLI's warnings about the fit issued as UserWarning.
TransferFunction tf_argument(const pybind11::object& tf, const Volume& volume, const std::string& units, const char* keyword);

/// A JSON value as the Python object json.loads gives.
pybind11::object json_object(const std::string& json_text);

}  // namespace vistf::python
