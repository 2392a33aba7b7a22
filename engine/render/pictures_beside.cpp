#include "engine/render/pictures_beside.hpp"

#include "engine/render/image_io.hpp"
#include "engine/util/sibling_path.hpp"

namespace vistf {

std::vector<std::string> write_pictures_beside(const std::filesystem::path& out, const NamedPictures& pictures) {
    std::vector<std::string> written;
    for (const auto& [suffix, picture] : pictures) {
        const auto path = beside(out, suffix);
        write_png(path, picture);
        written.push_back(path.string());
    }
    return written;
}

std::string picture_name(const std::string& suffix) {
    std::string name = suffix;
    if (name.starts_with("_")) name.erase(0, 1);
    if (name.ends_with(".png")) name.resize(name.size() - 4);
    return name;
}

}  // namespace vistf
