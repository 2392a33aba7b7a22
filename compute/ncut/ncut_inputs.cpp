#include "compute/ncut/ncut_inputs.hpp"

#include "engine/util/errors.hpp"

namespace vistf {

NcutParams::Method parse_ncut_method(const std::string& name) {
    if (name == "multiclass") return NcutParams::Method::multiclass;
    if (name == "recursive") return NcutParams::Method::recursive;
    throw OptionError("{method} must be multiclass or recursive, got \"" + literal_in_option_words(name) + "\"");
}

EigenMethod parse_eigen_method(const std::string& name) {
    if (name == "auto") return EigenMethod::automatic;
    for (const EigenMethod m : {EigenMethod::shift_invert, EigenMethod::lanczos, EigenMethod::dense})
        if (name == eigen_method_name(m)) return m;
    throw OptionError("{eigen-method} must be auto, shift-invert, lanczos or dense, got \"" + literal_in_option_words(name) + "\"");
}

NcutInput ncut_input(const io::Map2D& map, const io::Map2D* mask, const std::string& mask_file) {
    NcutInput in{map.width, map.height, map.values, {}};
    if (!mask) return in;
    if (mask->width != map.width || mask->height != map.height) {
        const std::string sizes = " is " + std::to_string(mask->width) + " x " + std::to_string(mask->height) + ", the map " + std::to_string(map.width) +
                                  " x " + std::to_string(map.height);
        if (mask_file.empty()) throw OptionError("{mask}" + sizes);
        throw InputError(mask_file + ": the mask" + sizes);
    }
    in.valid.resize(mask->values.size());
    for (std::size_t i = 0; i < mask->values.size(); ++i) in.valid[i] = mask->values[i] > 0;
    return in;
}

std::filesystem::path ncut_labels_csv(const std::filesystem::path& labels_png) {
    return labels_png.parent_path() / (labels_png.stem().string() + ".csv");
}

}  // namespace vistf
