#include "engine/util/sibling_path.hpp"

namespace vistf {

std::filesystem::path beside(const std::filesystem::path& p, const std::string& suffix) {
    std::string stem = p.filename().string();
    for (const std::string ext : {".nii.gz", ".json", ".nii", ".png"})
        if (stem.size() > ext.size() && stem.ends_with(ext)) {
            stem.resize(stem.size() - ext.size());
            return p.parent_path() / (stem + suffix);
        }
    return p.parent_path() / (p.stem().string() + suffix);
}

}  // namespace vistf
