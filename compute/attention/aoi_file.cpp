// AOI files from disk, with their mask images (kept apart from aoi.cpp so that the parser
// builds without the image codecs, e.g. in the fuzz targets).
#include <cctype>

#include "compute/attention/aoi.hpp"
#include "compute/attention/image_files.hpp"
#include "engine/io/bytes.hpp"

namespace vistf::attention {

std::vector<Aoi> read_aois(const std::filesystem::path& path) {
    std::string ext = path.extension().string();
    for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    if (ext == ".png" || ext == ".bmp" || ext == ".tga" || ext == ".pgm") {  // one mask: a single AOI, importance 1
        Aoi aoi;
        aoi.name = path.stem().string();
        aoi.shape = Aoi::Shape::mask;
        aoi.mask = read_grey_map(path);
        return {aoi};
    }
    const auto bytes = io::read_file(path);
    return parse_aois(std::string(io::as_text(bytes)), path.string(), path.parent_path(), read_grey_map);
}

}  // namespace vistf::attention
