#include "compute/attention/ranking.hpp"

#include <algorithm>
#include <filesystem>

#include "engine/util/errors.hpp"

namespace vistf::attention {

void validate(const RankingParams& params) {
    if (!params.selection.stimulus.empty()) throw OptionError("rank takes each image's own fixations; {stimulus} does not apply");
}

Ranking rank_visualizations(const std::vector<io::GazeRecording>& recordings, const std::vector<std::string>& image_paths,
                            const std::vector<Aoi>& aois, const RankingParams& params, const Progress& progress) {
    if (image_paths.empty()) throw InvalidParameter("the images", "none", "one or more images");
    validate(params);
    if (!params.stimulus_msg.empty()) {
        // Without a trial named by it, every image would get every fixation: identical rows.
        const bool named = std::any_of(recordings.begin(), recordings.end(), [](const auto& rec) {
            return std::any_of(rec.trials.begin(), rec.trials.end(), [](const auto& t) { return !t.stimulus.empty(); });
        });
        if (!named)
            throw OptionInputError("rank: {stimulus-msg} \"" + literal_in_option_words(params.stimulus_msg) +
                                   "\" matches no MSG line of the fixation files, so no trial names its image");
    }
    Ranking r;
    for (std::size_t i = 0; i < image_paths.size(); ++i) {
        progress.throw_if_cancelled("attention");
        RankedImage im;
        im.path = image_paths[i];
        im.stimulus = read_rgb_image(im.path);
        SelectionOptions opt = params.selection;
        opt.stimulus = std::filesystem::path(im.path).filename().string();
        im.fixations = select_fixations(recordings, im.stimulus.width, im.stimulus.height, opt);
        require_fixations(im.fixations, opt.stimulus);
        im.fixation_map = fixation_map(im.fixations, params.weighting, params.cutoff);
        r.rows.push_back({im.path, im.fixations.total.used, im.fixations.participants.size(), attention_quality(im.fixation_map, aois), 0});
        r.images.push_back(std::move(im));
        progress.report("attention", static_cast<double>(i + 1) / static_cast<double>(image_paths.size()));
    }
    rank_by_quality(r.rows);
    return r;
}

}  // namespace vistf::attention
