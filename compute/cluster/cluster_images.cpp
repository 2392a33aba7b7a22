#include "compute/cluster/cluster_images.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <deque>

#include "engine/render/text.hpp"

namespace vistf {

namespace {

// Cold (dark blue) -> cyan -> yellow -> hot (red), t in [0, 1].
std::array<float, 3> hot_to_cold(double t) {
    static const std::array<std::array<float, 3>, 5> stops{{{0.05f, 0.05f, 0.45f}, {0.0f, 0.6f, 0.9f}, {0.5f, 0.9f, 0.5f}, {1.0f, 0.85f, 0.1f}, {0.85f, 0.1f, 0.05f}}};
    t = std::clamp(t, 0.0, 1.0) * (stops.size() - 1);
    const auto i = std::min<std::size_t>(static_cast<std::size_t>(t), stops.size() - 2);
    const auto f = static_cast<float>(t - static_cast<double>(i));
    std::array<float, 3> c{};
    for (int k = 0; k < 3; ++k) c[k] = stops[i][k] + f * (stops[i + 1][k] - stops[i][k]);
    return c;
}

bool on_boundary(const std::vector<int>& labels, int m, int r, int c) {
    const int l = labels[static_cast<std::size_t>(r) * m + c];
    return (c + 1 < m && labels[static_cast<std::size_t>(r) * m + c + 1] != l) || (r + 1 < m && labels[static_cast<std::size_t>(r + 1) * m + c] != l);
}

RgbaImage paint(int m, int scale, auto&& colour_of) {
    RgbaImage img;
    img.width = img.height = static_cast<std::uint32_t>(m * scale);
    img.rgba.assign(std::size_t{img.width} * img.height * 4, 1.0f);
    for (int r = 0; r < m; ++r)
        for (int c = 0; c < m; ++c) {
            const std::array<float, 3> rgb = colour_of(r, c);
            for (int y = r * scale; y < (r + 1) * scale; ++y)
                for (int x = c * scale; x < (c + 1) * scale; ++x)
                    for (int k = 0; k < 3; ++k) img.rgba[(static_cast<std::size_t>(y) * img.width + x) * 4 + k] = rgb[k];
        }
    return img;
}

}  // namespace

RgbaImage u_matrix_image(const std::vector<float>& u, const std::vector<int>& labels, int m, int scale) {
    // Scaled between the 1st and 99th percentiles: a few dead neurons' ridges would
    // otherwise leave the rest of the map in one colour.
    std::vector<float> sorted(u);
    std::sort(sorted.begin(), sorted.end());
    const double lo = sorted[sorted.size() / 100], hi = sorted[sorted.size() - 1 - sorted.size() / 100];
    const double span = hi > lo ? hi - lo : 1.0;
    return paint(m, scale, [&](int r, int c) {
        if (!labels.empty() && on_boundary(labels, m, r, c)) return std::array<float, 3>{0.1f, 0.1f, 0.1f};
        return hot_to_cold((u[static_cast<std::size_t>(r) * m + c] - lo) / span);
    });
}

RgbaImage som_cluster_image(const std::vector<int>& labels, const std::vector<ClusterStyle>& styles, int m, int scale) {
    return paint(m, scale, [&](int r, int c) {
        const int l = labels[static_cast<std::size_t>(r) * m + c];
        if (l < 0 || static_cast<std::size_t>(l) >= styles.size()) return std::array<float, 3>{0, 0, 0};
        if (on_boundary(labels, m, r, c)) return std::array<float, 3>{0.1f, 0.1f, 0.1f};
        return styles[l].rgb;
    });
}

std::vector<std::array<int, 2>> cluster_label_neurons(const std::vector<int>& labels, int m, int k) {
    // Breadth-first distance from the neurons next to another cluster or the edge (1), through
    // neurons of the same cluster only.
    const auto at = [m](int r, int c) { return static_cast<std::size_t>(r) * m + c; };
    std::vector<int> depth(labels.size(), 0);
    std::deque<std::array<int, 2>> queue;
    for (int r = 0; r < m; ++r)
        for (int c = 0; c < m; ++c) {
            bool edge = false;
            for (int dr = -1; dr <= 1 && !edge; ++dr)
                for (int dc = -1; dc <= 1 && !edge; ++dc) {
                    const int rr = r + dr, cc = c + dc;
                    edge = rr < 0 || cc < 0 || rr >= m || cc >= m || labels[at(rr, cc)] != labels[at(r, c)];
                }
            if (edge) {
                depth[at(r, c)] = 1;
                queue.push_back({r, c});
            }
        }
    while (!queue.empty()) {
        const auto [r, c] = queue.front();
        queue.pop_front();
        for (int dr = -1; dr <= 1; ++dr)
            for (int dc = -1; dc <= 1; ++dc) {
                const int rr = r + dr, cc = c + dc;
                if (rr < 0 || cc < 0 || rr >= m || cc >= m || depth[at(rr, cc)] != 0 || labels[at(rr, cc)] != labels[at(r, c)]) continue;
                depth[at(rr, cc)] = depth[at(r, c)] + 1;
                queue.push_back({rr, cc});
            }
    }
    std::vector<std::array<int, 2>> best(static_cast<std::size_t>(k), {-1, -1});
    std::vector<int> best_depth(static_cast<std::size_t>(k), 0);
    for (int r = 0; r < m; ++r)
        for (int c = 0; c < m; ++c) {
            const int l = labels[at(r, c)];
            if (l < 0 || l >= k || depth[at(r, c)] <= best_depth[l]) continue;
            best_depth[l] = depth[at(r, c)];
            best[l] = {r, c};
        }
    return best;
}

void draw_cluster_ids(RgbaImage& image, const std::vector<int>& labels, int m, int scale, int k) {
    const float pixels = 13;
    const std::vector<std::array<int, 2>> where = cluster_label_neurons(labels, m, k);
    std::vector<std::array<int, 4>> drawn;  // x, y, w, h of the boxes so far
    const auto overlaps = [&](int x, int y, int w, int h) {
        return std::any_of(drawn.begin(), drawn.end(), [&](const auto& b) { return x < b[0] + b[2] && b[0] < x + w && y < b[1] + b[3] && b[1] < y + h; });
    };
    for (int i = 0; i < k; ++i) {
        if (where[i][0] < 0) continue;
        const std::string id = std::to_string(i + 1);
        // The label's box (draw_label pads by pixels / 6) centred on the neuron, kept inside the
        // picture; a box that would cover an earlier one moves by its size down, right, up or
        // left, whichever first covers none.
        const int pad = 2, w = text_width(id, pixels) + 2 * pad, h = static_cast<int>(pixels * 1.2f) + 2 * pad;
        const int max_x = std::max(0, static_cast<int>(image.width) - w), max_y = std::max(0, static_cast<int>(image.height) - h);
        int x = std::clamp(where[i][1] * scale + scale / 2 - w / 2, 0, max_x), y = std::clamp(where[i][0] * scale + scale / 2 - h / 2, 0, max_y);
        if (overlaps(x, y, w, h))
            for (const auto [dx, dy] : {std::array{0, h}, std::array{w, 0}, std::array{0, -h}, std::array{-w, 0}}) {
                const int nx = std::clamp(x + dx, 0, max_x), ny = std::clamp(y + dy, 0, max_y);
                if (!overlaps(nx, ny, w, h)) {
                    x = nx;
                    y = ny;
                    break;
                }
            }
        draw_label(image, x, y, id, pixels);
        drawn.push_back({x, y, w, h});
    }
}

RgbaImage cluster_legend_image(const std::vector<ClusterSummary>& clusters, const std::vector<ClusterStyle>& styles, const std::string& title) {
    constexpr int rows_per_column = 40, row_h = 20, header_y = 34, margin = 12, text_px = 13;
    // Column x offsets within one table: id, swatch, voxels, mean intensity, mean gradient
    // (numbers right-aligned at the next column's start).
    constexpr std::array<int, 6> x{0, 34, 74, 164, 274, 384};
    const int k = static_cast<int>(std::min(clusters.size(), styles.size()));
    const int tables = std::max(1, (k + rows_per_column - 1) / rows_per_column);
    const int rows = std::min(k, rows_per_column);
    RgbaImage img;
    img.width = static_cast<std::uint32_t>(std::max(2 * margin + tables * (x.back() + margin), 2 * margin + text_width(title, 16)));
    img.height = static_cast<std::uint32_t>(header_y + (rows + 1) * row_h + margin);
    img.rgba.assign(std::size_t{img.width} * img.height * 4, 1.0f);
    const std::array<float, 3> ink{0, 0, 0}, grey{0.45f, 0.45f, 0.45f};
    draw_text(img, margin, 8, title, 16, ink);
    const auto right = [&](int x_end, int y, const std::string& t, std::array<float, 3> rgb) { draw_text(img, x_end - 6 - text_width(t, text_px), y, t, text_px, rgb); };
    for (int t = 0; t < tables; ++t) {
        const int x0 = margin + t * (x.back() + margin);
        draw_text(img, x0, header_y, "id", text_px, grey);
        draw_text(img, x0 + x[1], header_y, "colour", text_px, grey);
        right(x0 + x[3], header_y, "voxels", grey);
        right(x0 + x[4], header_y, "mean intensity", grey);
        right(x0 + x[5], header_y, "mean gradient", grey);
    }
    for (int i = 0; i < k; ++i) {
        const int x0 = margin + (i / rows_per_column) * (x.back() + margin), y = header_y + (i % rows_per_column + 1) * row_h;
        draw_text(img, x0, y, std::to_string(i + 1), text_px, ink);
        for (int yy = y + 2; yy < y + row_h - 3; ++yy)
            for (int xx = x0 + x[1]; xx < x0 + x[1] + 30; ++xx)
                for (int c = 0; c < 3; ++c) img.rgba[(static_cast<std::size_t>(yy) * img.width + xx) * 4 + c] = styles[i].rgb[c];
        char buf[3][32];
        std::snprintf(buf[0], sizeof buf[0], "%zu", clusters[i].voxels);
        std::snprintf(buf[1], sizeof buf[1], "%.2f", clusters[i].mean_intensity);
        std::snprintf(buf[2], sizeof buf[2], "%.3f", clusters[i].mean_gradient);
        for (int c = 0; c < 3; ++c) right(x0 + x[3 + c], y, buf[c], ink);
    }
    return img;
}

SomLevelPictures som_level_pictures(const ClusterResult& r, int m, const std::string& title) {
    const int scale = std::max(1, 512 / m), k = r.centres.k;
    SomLevelPictures p{u_matrix_image(r.u_matrix, r.neuron_cluster, m, scale), som_cluster_image(r.neuron_cluster, r.overview, m, scale),
                       cluster_legend_image(r.clusters, r.overview, title)};
    draw_cluster_ids(p.u_matrix, r.neuron_cluster, m, scale, k);
    draw_cluster_ids(p.som, r.neuron_cluster, m, scale, k);
    return p;
}

}  // namespace vistf
