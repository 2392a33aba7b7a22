#include "ui/python/src/method_args.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <string>
#include <utility>

#include "engine/io/volume_reader.hpp"
#include "engine/render/view_frame.hpp"
#include "engine/tf/interop/foreign_tf.hpp"
#include "engine/tf/presets.hpp"
#include "engine/util/errors.hpp"
#include "ui/python/src/bindings.hpp"
#include "ui/python/src/python_progress.hpp"

namespace py = pybind11;

namespace vistf::python {

bool is_path(const py::handle& value) { return py::isinstance<py::str>(value) || py::hasattr(value, "__fspath__"); }

std::string path_string(const py::handle& value) { return py::str(py::module_::import("os").attr("fspath")(value)); }

std::shared_ptr<Volume> volume_argument(const py::object& value, const char* keyword) {
    if (py::isinstance<Volume>(value)) return value.cast<std::shared_ptr<Volume>>();
    if (!is_path(value)) throw py::value_error(std::string(keyword) + " must be a vistf.Volume or a volume file's path");
    const std::string path = path_string(value);
    auto volume = run_released(py::none(), [&](const Progress& p) {
        io::ReadOptions options;
        options.progress = &p;
        return std::make_shared<Volume>(io::read_volume(path, options));
    });
    warn_all(volume->warnings);
    return volume;
}

std::string keyword_words(const std::string& message) {
    // Longest first: --tf-units before --tf.
    static const std::pair<const char*, const char*> kFlags[] = {{"--tf-units", "tf_units"}, {"--tf", "tf"}, {"--up", "up"}, {"--flip", "flip"}};
    const auto word_char = [](char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_'; };
    std::string out;
    std::size_t i = 0;
    while (i < message.size()) {
        bool replaced = false;
        if (i == 0 || !word_char(message[i - 1]))
            for (const auto& [flag, keyword] : kFlags) {
                const std::size_t n = std::char_traits<char>::length(flag);
                if (message.compare(i, n, flag) == 0 && (i + n == message.size() || !word_char(message[i + n]))) {
                    out += keyword;
                    i += n;
                    replaced = true;
                    break;
                }
            }
        if (!replaced) out += message[i++];
    }
    return out;
}

std::array<std::int64_t, 2> int_pair_argument(const py::handle& value, const char* keyword, const char* form) {
    const auto wrong = [&] { return py::value_error(std::string(keyword) + " must be " + form + ", got " + std::string(py::repr(value))); };
    if (py::isinstance<py::str>(value) || py::isinstance<py::bytes>(value) || !py::isinstance<py::sequence>(value)) throw wrong();
    const auto items = py::reinterpret_borrow<py::sequence>(value);
    if (items.size() != 2) throw wrong();
    std::array<std::int64_t, 2> out{};
    for (std::size_t k = 0; k < 2; ++k) {
        const py::object item = items[k];
        if (py::isinstance<py::bool_>(item) || !PyIndex_Check(item.ptr())) throw wrong();  // ints and numpy's integers
        try {
            out[k] = item.cast<std::int64_t>();
        } catch (const py::cast_error&) {
            throw wrong();  // beyond 64 bits
        }
    }
    return out;
}

std::array<std::uint32_t, 2> size_argument(const std::array<std::int64_t, 2>& size) {
    for (const auto v : size)
        if (v < 16 || v > 8192) throw InvalidParameter("size", v, "16..8192 pixels a side");
    return {static_cast<std::uint32_t>(size[0]), static_cast<std::uint32_t>(size[1])};
}

std::array<std::uint32_t, 2> size_argument(const py::handle& size) { return size_argument(int_pair_argument(size, "size", "(width, height)")); }

ViewFrame view_frame_argument(const Volume& volume, const std::optional<std::string>& up, const std::vector<std::string>& flip) {
    return view_frame(volume.patient_axes, parse_keywords([&] { return parse_view_frame_options(up, flip); }));
}

CameraSpec camera_argument(const std::optional<std::string>& view, double azimuth, double elevation, const std::optional<std::string>& up,
                           const std::vector<std::string>& flip, const Volume& volume) {
    CameraSpec cam;
    cam.axis_view = view;
    cam.azimuth_deg = azimuth;
    cam.elevation_deg = elevation;
    validate(cam);
    cam.frame = view_frame_argument(volume, up, flip);
    return cam;
}

io::Map2D map_argument(const py::object& value, const char* keyword) {
    if (is_path(value)) {
        const std::string path = path_string(value);
        return io::read_map(path);
    }
    if (!py::isinstance<py::array>(value)) throw py::value_error(std::string(keyword) + " must be a 2-D numpy array or a map file's path (PNG, CSV, .npy)");
    const auto a = py::array_t<float, py::array::c_style | py::array::forcecast>::ensure(value);
    if (!a || a.ndim() != 2 || a.shape(0) < 1 || a.shape(1) < 1)
        throw py::value_error(std::string(keyword) + " must be a non-empty 2-D (height, width) numeric array");
    io::Map2D m;
    m.height = static_cast<int>(a.shape(0));
    m.width = static_cast<int>(a.shape(1));
    m.values.assign(a.data(), a.data() + a.size());
    return m;
}

py::array map_array(const io::Map2D& map) {
    py::array_t<float> a({static_cast<py::ssize_t>(map.height), static_cast<py::ssize_t>(map.width)});
    std::copy(map.values.begin(), map.values.end(), a.mutable_data());
    return a;
}

py::array label_array(int width, int height, const std::vector<int>& labels) {
    py::array_t<std::int32_t> a({static_cast<py::ssize_t>(height), static_cast<py::ssize_t>(width)});
    std::copy(labels.begin(), labels.end(), a.mutable_data());
    return a;
}

py::array rgba8_array(int width, int height, std::vector<std::uint8_t> rgba) {
    auto* pixels = new std::vector<std::uint8_t>(std::move(rgba));
    const py::capsule owner(pixels, [](void* p) { delete static_cast<std::vector<std::uint8_t>*>(p); });
    return py::array_t<std::uint8_t>({static_cast<py::ssize_t>(height), static_cast<py::ssize_t>(width), py::ssize_t{4}}, pixels->data(), owner);
}

attention::Map attention_map_argument(const py::object& value, const char* keyword) {
    if (is_path(value)) return attention::read_grey_map(path_string(value));
    if (!py::isinstance<py::array>(value)) throw py::value_error(std::string(keyword) + " must be a 2-D numpy array or an image file's path");
    const auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(value);
    if (!a || a.ndim() != 2 || a.shape(0) < 1 || a.shape(1) < 1)
        throw py::value_error(std::string(keyword) + " must be a non-empty 2-D (height, width) numeric array");
    attention::Map m(static_cast<int>(a.shape(1)), static_cast<int>(a.shape(0)));
    std::copy(a.data(), a.data() + a.size(), m.v.begin());
    return m;
}

py::array attention_map_array(const attention::Map& map) {
    py::array_t<double> a({static_cast<py::ssize_t>(map.height), static_cast<py::ssize_t>(map.width)});
    std::copy(map.v.begin(), map.v.end(), a.mutable_data());
    return a;
}

attention::RgbImage rgb_image_argument(const py::object& value, const char* keyword) {
    if (is_path(value)) return attention::read_rgb_image(path_string(value));
    const auto a = py::array_t<std::uint8_t, py::array::c_style>::ensure(value);
    if (!a || !py::isinstance<py::array>(value) || !value.cast<py::array>().dtype().is(py::dtype::of<std::uint8_t>()) || a.ndim() != 3 ||
        (a.shape(2) != 3 && a.shape(2) != 4) || a.shape(0) < 1 || a.shape(1) < 1)
        throw py::value_error(std::string(keyword) + " must be an image file's path or a (height, width, 3 or 4) uint8 array");
    attention::RgbImage img;
    img.height = static_cast<int>(a.shape(0));
    img.width = static_cast<int>(a.shape(1));
    const auto channels = static_cast<std::size_t>(a.shape(2));
    img.rgb.resize(3 * static_cast<std::size_t>(img.width) * static_cast<std::size_t>(img.height));
    const std::uint8_t* p = a.data();
    for (std::size_t i = 0; i < img.rgb.size() / 3; ++i)
        for (std::size_t k = 0; k < 3; ++k) img.rgb[3 * i + k] = p[channels * i + k] / 255.0f;
    return img;
}

py::array rgb_image_array(const attention::RgbImage& image) { return rgba8_array(image.width, image.height, image.to_rgba8()); }

TfChoice tf_choice(const py::handle& path_or_name) {
    const std::string argument = path_string(path_or_name);
    // A preset's name has neither a folder nor an extension: what has one names a file, and a
    // missing file is a bad input (OSError), not a misspelt preset. FILE:NAME reads FILE.
    const bool names_a_file = !py::isinstance<py::str>(path_or_name) || argument.find_first_of("/\\") != std::string::npos ||
                              argument.ends_with(".json") || argument.ends_with(".vp") || argument.ends_with(".xml");
    std::error_code ec;
    if (names_a_file && !std::filesystem::exists(tf_argument_file(argument), ec))
        throw InputError(argument + ": no such transfer-function file");
    return parse_keywords([&] { return choose_tf(argument); });
}

TransferFunction tf_argument(const py::object& tf, const Volume& volume, const std::string& units, const char* keyword) {
    TfChoice choice;
    if (py::isinstance<TransferFunction>(tf)) choice.file = tf.cast<TransferFunction>();  // as a TF file is taken
    else if (is_path(tf)) choice = tf_choice(tf);
    else throw py::value_error(std::string(keyword) + " must be a TransferFunction, a TF file's path or a preset name");
    const TfUnits u = parse_keywords([&] { return parse_tf_units(units); });
    TransferFunction fitted = choice.for_volume(volume, u);
    std::vector<std::string> warnings = tf_fit_warnings(choice, fitted, volume, volume.source.empty() ? "the volume" : volume.source, u);
    for (auto& w : warnings) w = keyword_words(w);
    warn_all(warnings);
    return fitted;
}

py::object json_object(const std::string& json_text) { return py::module_::import("json").attr("loads")(json_text); }

}  // namespace vistf::python
