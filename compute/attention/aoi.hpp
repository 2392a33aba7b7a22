#pragma once
// Areas of interest and how much attention they received (thesis section 6.1).
//
// AOI files are JSON: {"aois": [{"name": "tumour", "importance": 2, "circle": [cx, cy, r]},
// {"name": "vessel", "polygon": [[x, y], ...]}, {"name": "bone", "mask": "bone.png"}]}.
// Coordinates are stimulus pixels with the origin at the image's top-left corner; a pixel
// (i, j) belongs to a shape when its centre (i + 0.5, j + 0.5) does (even-odd rule for
// polygons). Masks are images of the stimulus's size (non-zero = inside), relative to the
// JSON file's folder. `importance` defaults to 1. AOIs may overlap; each is counted alone.
//
// Attention percentage (eq. 6.1): ap_i = 100 * sum of the fixation map over AOI i / sum over
// the whole stimulus. Weighted quality (eq. 6.2): Q = sum_i importance_i * ap_i / 100, the
// share of attention on the AOIs weighted by how much they matter: with importances that sum
// to 1, Q is in [0, 1]. Visualisations of one dataset are ranked by Q, highest first.
#include <array>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "compute/attention/map.hpp"

namespace vistf::attention {

struct Aoi {
    std::string name;
    double importance = 1.0;
    enum class Shape { circle, polygon, mask } shape = Shape::circle;
    double cx = 0, cy = 0, r = 0;
    std::vector<std::array<double, 2>> polygon;
    Map mask;  ///< loaded mask (Shape::mask)
};

/// `load_mask` reads a mask image (given the path resolved against the JSON file's folder).
std::vector<Aoi> parse_aois(const std::string& json_text, const std::string& name, const std::filesystem::path& base_dir,
                            const std::function<Map(const std::filesystem::path&)>& load_mask);
/// Reads an AOI file; masks are read with read_grey_map (aoi_file.cpp). A mask image given
/// directly (.png, .bmp, .tga, .pgm) is one AOI named after the file, importance 1.
std::vector<Aoi> read_aois(const std::filesystem::path& path);

/// 1 inside the AOI, 0 outside, on a width x height grid. Throws InputError when a mask has
/// another size or the AOI covers no pixel.
Map rasterize(const Aoi& aoi, int width, int height);

/// 1 on each AOI's outline (its pixels with a 4-neighbour outside it, or on the image's
/// edge), 0 elsewhere: what overlays draw the AOIs with.
Map aoi_outlines(const std::vector<Aoi>& aois, int width, int height);

struct AoiAttention {
    std::string name;
    double importance = 1, ap = 0;
    std::size_t pixels = 0;
};

struct AttentionQuality {
    std::vector<AoiAttention> aois;
    double ap_outside = 0;  ///< attention on no AOI at all, percent
    double quality = 0;     ///< Q
};

/// Throws InputError when the fixation map is empty (sums to zero) or has negative values.
AttentionQuality attention_quality(const Map& fixation_map, const std::vector<Aoi>& aois);

struct RankedVisualization {
    std::string image;
    std::size_t fixations_used = 0, participants = 0;
    AttentionQuality quality;
    int rank = 0;  ///< 1 = best
};

/// Assigns ranks by Q (ties share the better rank) and sorts best first; stable otherwise.
void rank_by_quality(std::vector<RankedVisualization>& rows);
std::string ranking_csv(const std::vector<RankedVisualization>& rows);
std::string ranking_markdown(const std::vector<RankedVisualization>& rows);

}  // namespace vistf::attention
