#include "compute/cluster/importance_file.hpp"

#include <cmath>

#include <nlohmann/json.hpp>

#include "engine/io/bytes.hpp"
#include "engine/util/errors.hpp"

namespace vistf {

std::vector<double> parse_importance_weights(std::string_view text, const std::string& name) {
    const nlohmann::json j = nlohmann::json::parse(text.begin(), text.end(), nullptr, false);
    if (j.is_discarded() || !j.is_array() || j.empty()) throw InputError(name + ": not a JSON array of importance weights, one per cluster in id order");
    std::vector<double> w;
    for (const auto& v : j) {
        if (!v.is_number() || !std::isfinite(v.get<double>()) || v.get<double>() < 0)
            throw InputError(name + ": weight " + std::to_string(w.size() + 1) + " is not a finite number >= 0");
        w.push_back(v.get<double>());
    }
    return w;
}

std::vector<double> load_importance_weights(const std::filesystem::path& path) {
    const io::Bytes bytes = io::read_file(path);
    return parse_importance_weights(std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()), path.string());
}

}  // namespace vistf
