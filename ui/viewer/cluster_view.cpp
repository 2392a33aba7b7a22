#include "ui/viewer/cluster_view.hpp"

#include <algorithm>
#include <cstdio>
#include <fstream>

#include <nlohmann/json.hpp>

#include "compute/cluster/cluster_images.hpp"
#include "compute/cluster/som.hpp"
#include "engine/util/errors.hpp"

namespace vistf::viewer {

void begin_clusters(ClusterView& v, ClusterSession session, const std::string& path) {
    v = ClusterView{};
    v.styles = session.overview;
    v.shown.assign(v.styles.size(), 1);
    v.u_matrix = u_matrix(session.som);
    v.session = std::move(session);
    v.path = v.save_path = path;
    v.active = true;
}

std::vector<ClusterStyle> shown_styles(const ClusterView& v) {
    std::vector<ClusterStyle> s = v.styles;
    for (std::size_t i = 0; i < s.size() && i < v.shown.size(); ++i)
        if (!v.shown[i]) s[i].opacity = 0;
    return s;
}

std::vector<int> shown_clusters(const ClusterView& v) {
    std::vector<int> out;
    for (std::size_t i = 0; i < v.shown.size(); ++i)
        if (v.shown[i]) out.push_back(static_cast<int>(i));
    return out;
}

void set_overview(ClusterView& v, double alpha, double beta) {
    if (!v.session) return;
    v.alpha = alpha;
    v.beta = beta;
    std::vector<double> mean_i, mean_g;
    for (const auto& c : v.session->clusters) {
        mean_i.push_back(c.mean_intensity);
        mean_g.push_back(c.mean_gradient);
    }
    OverviewParams params;  // the sliders are eq. 4.11's alpha and beta
    params.style = OverviewParams::Style::eq411;
    params.alpha = alpha;
    params.beta = beta;
    v.styles = overview_styles(v.session->centres, mean_i, mean_g, params);
    v.sliders_overview = true;
}

void restore_overview(ClusterView& v) {
    if (!v.session) return;
    v.styles = v.session->overview;
    v.sliders_overview = false;
}

std::vector<std::string> overview_lines(const ClusterView& v) {
    if (!v.session) return {};
    char line[200];
    if (v.sliders_overview) {
        std::snprintf(line, sizeof line, "overview: eq. 4.11 at the sliders' alpha %.3f, beta %.4f", v.alpha, v.beta);
        return {line};
    }
    if (!v.run_style) return {"overview: as the session file saved it"};
    const bool balanced = *v.run_style == OverviewParams::Style::visibility;
    std::vector<std::string> out{balanced ? "overview: visibility style (eq. 4.11's opacities balanced by visibility)"
                                          : "overview: eq. 4.11 style (the thesis's opacities)"};
    if (!v.visibility) {
        out.emplace_back("(its visibility was measured before the weight edit)");
        return out;
    }
    const ClusterVisibilityResult& vis = *v.visibility;
    if (balanced) std::snprintf(line, sizeof line, "D_JS to the target %.4f -> %.4f", vis.js_before(), vis.js_after());
    else std::snprintf(line, sizeof line, "D_JS to the target %.4f", vis.js_after());
    out.emplace_back(line);
    std::snprintf(line, sizeof line, "%zu of %d clusters get 1%% of the visibility or more", vis.clusters_seen(0.01), v.session->centres.k);
    out.emplace_back(line);
    return out;
}

std::optional<double> visibility_share(const ClusterView& v, int i) {
    if (!v.session || v.sliders_overview || !v.visibility || i < 0 || static_cast<std::size_t>(i) >= v.visibility->share_after.size()) return std::nullopt;
    return v.visibility->share_after[static_cast<std::size_t>(i)];
}

bool show_structure(ClusterView& v, const std::string& name) {
    if (!v.session) return false;
    const auto it = std::find_if(v.session->structures.begin(), v.session->structures.end(), [&](const Structure& s) { return s.name == name; });
    if (it == v.session->structures.end()) return false;
    std::fill(v.shown.begin(), v.shown.end(), 0);
    for (const int c : it->clusters)
        if (c >= 0 && c < static_cast<int>(v.shown.size())) {
            v.shown[static_cast<std::size_t>(c)] = 1;
            v.styles[static_cast<std::size_t>(c)] = {it->rgb, it->opacity};
        }
    return true;
}

namespace {

Structure* find_structure(ClusterView& v, const std::string& name) {
    if (!v.session) return nullptr;
    auto& all = v.session->structures;
    const auto it = std::find_if(all.begin(), all.end(), [&](const Structure& s) { return s.name == name; });
    return it == all.end() ? nullptr : &*it;
}

}  // namespace

bool show_fused(ClusterView& v, const std::vector<std::string>& names) {
    std::vector<const Structure*> found;
    for (const auto& n : names) {
        const Structure* st = find_structure(v, n);
        if (!st) return false;
        found.push_back(st);
    }
    std::fill(v.shown.begin(), v.shown.end(), 0);
    for (const Structure* st : found)
        for (const int c : st->clusters)
            if (c >= 0 && c < static_cast<int>(v.shown.size())) {
                v.shown[static_cast<std::size_t>(c)] = 1;
                v.styles[static_cast<std::size_t>(c)] = {st->rgb, st->opacity};
            }
    return true;
}

void rename_structure(ClusterView& v, const std::string& from, const std::string& to) {
    Structure* st = find_structure(v, from);
    if (!st) throw UsageError("no saved structure \"" + from + "\"");
    if (to.empty()) throw UsageError("a structure needs a name");
    if (to != from && find_structure(v, to)) throw UsageError("a structure \"" + to + "\" exists already");
    st->name = to;
}

void restyle_structure(ClusterView& v, const std::string& name, const std::array<float, 3>& rgb, float opacity) {
    Structure* st = find_structure(v, name);
    if (!st) throw UsageError("no saved structure \"" + name + "\"");
    const auto in01 = [](float x) { return x >= 0 && x <= 1; };
    if (!std::all_of(rgb.begin(), rgb.end(), in01) || !in01(opacity)) throw UsageError("a structure's colour and opacity are in [0, 1]");
    st->rgb = rgb;
    st->opacity = opacity;
    for (const int c : st->clusters)
        if (c >= 0 && c < static_cast<int>(v.shown.size()) && v.shown[static_cast<std::size_t>(c)]) v.styles[static_cast<std::size_t>(c)] = {rgb, opacity};
}

std::vector<std::string> fuse_selection(const ClusterView& v) {
    std::vector<std::string> out;
    if (!v.session) return out;
    for (std::size_t i = 0; i < v.session->structures.size() && i < v.fuse.size(); ++i)
        if (v.fuse[i]) out.push_back(v.session->structures[i].name);
    return out;
}

int cluster_at(const ClusterView& v, double x, double y) {
    if (!v.session || x < 0 || y < 0 || x >= 1 || y >= 1) return -1;
    const int m = v.session->som.size;
    const std::size_t neuron = static_cast<std::size_t>(static_cast<int>(y * m) * m + static_cast<int>(x * m));
    return neuron < v.session->neuron_cluster.size() ? v.session->neuron_cluster[neuron] : -1;
}

void toggle(ClusterView& v, int cluster) {
    if (cluster >= 0 && cluster < static_cast<int>(v.shown.size())) v.shown[static_cast<std::size_t>(cluster)] ^= 1;
}

Pixels som_picture(const ClusterView& v, int scale, bool numbered) {
    if (!v.session) return {};
    std::vector<ClusterStyle> s = v.styles;
    for (std::size_t i = 0; i < s.size(); ++i)
        if (i < v.shown.size() && !v.shown[i])
            for (float& c : s[i].rgb) c *= 0.2f;
    const int m = v.session->som.size;
    RgbaImage img = v.over_u_matrix && v.u_matrix.size() == v.session->neuron_cluster.size() ? u_matrix_image(v.u_matrix, v.session->neuron_cluster, m, scale)
                                                                                         : som_cluster_image(v.session->neuron_cluster, s, m, scale);
    if (v.over_u_matrix)  // hidden clusters dimmed here too
        for (std::uint32_t y = 0; y < img.height; ++y)
            for (std::uint32_t x = 0; x < img.width; ++x) {
                const int c = v.session->neuron_cluster[static_cast<std::size_t>(y / static_cast<std::uint32_t>(scale)) * static_cast<std::size_t>(m) + x / static_cast<std::uint32_t>(scale)];
                if (c >= 0 && static_cast<std::size_t>(c) < v.shown.size() && !v.shown[static_cast<std::size_t>(c)])
                    for (int k = 0; k < 3; ++k) img.rgba[(std::size_t{y} * img.width + x) * 4 + static_cast<std::size_t>(k)] *= 0.25f;
            }
    if (numbered) draw_cluster_ids(img, v.session->neuron_cluster, m, scale, static_cast<int>(v.styles.size()));
    return {img.width, img.height, img.to_rgba8()};
}

bool is_cluster_session(const std::string& path) {
    std::ifstream in(path);
    if (!in) return false;
    try {
        const nlohmann::json j = nlohmann::json::parse(in);
        return j.is_object() && j.value("format", std::string()) == kClusterSessionFormat;
    } catch (const nlohmann::json::exception&) {
        return false;
    }
}

}  // namespace vistf::viewer
