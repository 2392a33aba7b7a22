#include "ui/viewer/attention_view.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

namespace vistf::viewer {

attention::AttentionParams attention_params(const AttentionView& v, const std::string& stimulus_name) {
    attention::AttentionParams p;
    p.fixation_files = v.fixation_files;
    p.stimulus_msg = v.stimulus_msg;
    p.selection.eye = attention::parse_eye_choice(kEyeChoices[std::clamp(v.eye, 0, 3)]);
    p.selection.stimulus = stimulus_name;
    p.weighting = v.duration_weighting ? attention::FixationWeighting::duration : attention::FixationWeighting::participants;
    p.cutoff_cycles = v.cutoff;
    p.aoi_file = v.aoi_path;
    return p;
}

AttentionAnalysis analyse(const attention::RgbImage& stimulus, const attention::AttentionParams& params, const std::string& name, const Progress& progress) {
    attention::AttentionResult r = attention::analyse_attention(stimulus.width, stimulus.height, params, progress);
    Pixels overlay = attention_picture(stimulus, r.map, r.aois);
    return {std::move(r), std::move(overlay), name};
}

void show(AttentionView& v, AttentionAnalysis a) {
    v.result = std::move(a.result);
    v.overlay = std::move(a.overlay);
    v.stimulus_name = std::move(a.stimulus_name);
}

void clear_result(AttentionView& v) {
    v.result.reset();
    v.overlay = {};
    v.stimulus_name.clear();
}

Pixels attention_picture(const attention::RgbImage& stimulus, const attention::Map& map, const std::vector<attention::Aoi>& aois) {
    const attention::RgbImage heat = attention::with_outline(attention::heat_overlay(stimulus, map), attention::aoi_outlines(aois, stimulus.width, stimulus.height));
    return Pixels{static_cast<std::uint32_t>(heat.width), static_cast<std::uint32_t>(heat.height), heat.to_rgba8()};
}

std::string attention_summary(const AttentionView& v) {
    if (!v.result) return "";
    const auto& r = *v.result;
    char buf[160];
    std::string s;
    if (r.quality) {
        std::snprintf(buf, sizeof buf, "Q %.3f:", r.quality->quality);
        s = buf;
        for (const auto& a : r.quality->aois) {
            std::snprintf(buf, sizeof buf, " %s %.1f %%,", a.name.c_str(), a.ap);
            s += buf;
        }
        std::snprintf(buf, sizeof buf, " outside %.1f %% ", r.quality->ap_outside);
        s += buf;
    }
    std::snprintf(buf, sizeof buf, "(%zu fixations, %zu participants)", r.fixations.total.used, r.fixations.participants.size());
    return s + buf;
}

attention::RgbImage rgb_of(const Pixels& p) {
    attention::RgbImage im{static_cast<int>(p.width), static_cast<int>(p.height), {}};
    im.rgb.resize(std::size_t{p.width} * p.height * 3);
    for (std::size_t i = 0; i < std::size_t{p.width} * p.height; ++i)
        for (std::size_t k = 0; k < 3; ++k) im.rgb[3 * i + k] = p.rgba[4 * i + k] / 255.0f;
    return im;
}

Pixels fit_into(const Pixels& p, std::uint32_t w, std::uint32_t h) {
    Pixels out{w, h, std::vector<std::uint8_t>(std::size_t{w} * h * 4, 0)};
    for (std::size_t i = 3; i < out.rgba.size(); i += 4) out.rgba[i] = 255;
    if (p.width == 0 || p.height == 0 || w == 0 || h == 0) return out;
    const double s = std::min(double(w) / p.width, double(h) / p.height);
    const auto sw = static_cast<std::uint32_t>(std::max(1.0, std::floor(p.width * s))), sh = static_cast<std::uint32_t>(std::max(1.0, std::floor(p.height * s)));
    const std::uint32_t x0 = (w - std::min(sw, w)) / 2, y0 = (h - std::min(sh, h)) / 2;
    for (std::uint32_t y = 0; y < sh && y0 + y < h; ++y) {
        const std::uint32_t sy = std::min(p.height - 1, static_cast<std::uint32_t>((y + 0.5) / s));
        for (std::uint32_t x = 0; x < sw && x0 + x < w; ++x) {
            const std::uint32_t sx = std::min(p.width - 1, static_cast<std::uint32_t>((x + 0.5) / s));
            std::copy_n(p.rgba.begin() + static_cast<std::ptrdiff_t>(4 * (std::size_t(sy) * p.width + sx)), 4,
                        out.rgba.begin() + static_cast<std::ptrdiff_t>(4 * (std::size_t(y0 + y) * w + x0 + x)));
        }
    }
    return out;
}

}  // namespace vistf::viewer
