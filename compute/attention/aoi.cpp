#include "compute/attention/aoi.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include <nlohmann/json.hpp>

#include "engine/util/errors.hpp"

namespace vistf::attention {

namespace {

double finite_number(const nlohmann::json& v, const std::string& where) {
    if (!v.is_number()) throw InputError(where + " must be a number");
    const double d = v.get<double>();
    if (!std::isfinite(d)) throw InputError(where + " must be finite");
    return d;
}

bool inside_polygon(const std::vector<std::array<double, 2>>& poly, double x, double y) {
    bool in = false;
    for (std::size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++) {
        const auto& a = poly[i];
        const auto& b = poly[j];
        if ((a[1] > y) != (b[1] > y) && x < (b[0] - a[0]) * (y - a[1]) / (b[1] - a[1]) + a[0]) in = !in;
    }
    return in;
}

std::string format(double v, int digits) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.*f", digits, v);
    return buf;
}

}  // namespace

std::vector<Aoi> parse_aois(const std::string& text, const std::string& name, const std::filesystem::path& base_dir,
                            const std::function<Map(const std::filesystem::path&)>& load_mask) {
    nlohmann::json j;
    try {
        j = nlohmann::json::parse(text);
    } catch (const nlohmann::json::exception& e) {  // parse errors, and numbers out of range
        throw InputError(name + ": not valid JSON (" + e.what() + ")");
    }
    if (!j.is_object() || !j.contains("aois") || !j["aois"].is_array() || j["aois"].empty())
        throw InputError(name + ": expected {\"aois\": [...]} with at least one AOI");
    std::vector<Aoi> out;
    for (std::size_t k = 0; k < j["aois"].size(); ++k) {
        const auto& a = j["aois"][k];
        const std::string where = name + ": aois[" + std::to_string(k) + "]";
        if (!a.is_object()) throw InputError(where + " must be an object");
        Aoi aoi;
        aoi.name = a.contains("name") && a["name"].is_string() ? a["name"].get<std::string>() : "aoi" + std::to_string(k + 1);
        if (a.contains("importance")) aoi.importance = finite_number(a["importance"], where + ".importance");
        if (aoi.importance < 0) throw InputError(where + ".importance must not be negative");
        const int shapes = static_cast<int>(a.contains("circle")) + static_cast<int>(a.contains("polygon")) + static_cast<int>(a.contains("mask"));
        if (shapes != 1) throw InputError(where + " (" + aoi.name + ") needs exactly one of \"circle\", \"polygon\", \"mask\"");
        if (a.contains("circle")) {
            const auto& c = a["circle"];
            if (!c.is_array() || c.size() != 3) throw InputError(where + ".circle must be [cx, cy, r]");
            aoi.shape = Aoi::Shape::circle;
            aoi.cx = finite_number(c[0], where + ".circle[0]");
            aoi.cy = finite_number(c[1], where + ".circle[1]");
            aoi.r = finite_number(c[2], where + ".circle[2]");
            if (!(aoi.r > 0)) throw InputError(where + ".circle radius must be positive");
        } else if (a.contains("polygon")) {
            const auto& p = a["polygon"];
            if (!p.is_array() || p.size() < 3) throw InputError(where + ".polygon needs at least three [x, y] points");
            aoi.shape = Aoi::Shape::polygon;
            for (std::size_t i = 0; i < p.size(); ++i) {
                if (!p[i].is_array() || p[i].size() != 2) throw InputError(where + ".polygon[" + std::to_string(i) + "] must be [x, y]");
                aoi.polygon.push_back({finite_number(p[i][0], where + ".polygon"), finite_number(p[i][1], where + ".polygon")});
            }
        } else {
            if (!a["mask"].is_string()) throw InputError(where + ".mask must be a file name");
            aoi.shape = Aoi::Shape::mask;
            const std::filesystem::path m(a["mask"].get<std::string>());
            aoi.mask = load_mask(m.is_absolute() ? m : base_dir / m);
        }
        out.push_back(std::move(aoi));
    }
    return out;
}

Map rasterize(const Aoi& aoi, int width, int height) {
    Map m(width, height);
    if (aoi.shape == Aoi::Shape::mask) {
        if (aoi.mask.width != width || aoi.mask.height != height)
            throw InputError("AOI \"" + aoi.name + "\": mask is " + std::to_string(aoi.mask.width) + " x " + std::to_string(aoi.mask.height) + ", the stimulus " +
                             std::to_string(width) + " x " + std::to_string(height));
        for (std::size_t i = 0; i < m.size(); ++i) m.v[i] = aoi.mask.v[i] > 0 ? 1.0 : 0.0;
    } else {
        for (int y = 0; y < height; ++y)
            for (int x = 0; x < width; ++x) {
                const double px = x + 0.5, py = y + 0.5;
                const bool in = aoi.shape == Aoi::Shape::circle ? (px - aoi.cx) * (px - aoi.cx) + (py - aoi.cy) * (py - aoi.cy) <= aoi.r * aoi.r
                                                                : inside_polygon(aoi.polygon, px, py);
                m.at(x, y) = in ? 1.0 : 0.0;
            }
    }
    if (sum(m) == 0) throw InputError("AOI \"" + aoi.name + "\" covers no pixel of the " + std::to_string(width) + " x " + std::to_string(height) + " stimulus");
    return m;
}

AttentionQuality attention_quality(const Map& f, const std::vector<Aoi>& aois) {
    double total = 0;
    for (double v : f.v) {
        if (!(v >= 0)) throw InputError("attention: the fixation map has negative or NaN values");
        total += v;
    }
    if (!(total > 0)) throw InputError("attention: the fixation map is empty (no fixation on the stimulus)");
    AttentionQuality q;
    Map any(f.width, f.height);
    for (const auto& aoi : aois) {
        const Map m = rasterize(aoi, f.width, f.height);
        double inside = 0;
        for (std::size_t i = 0; i < m.size(); ++i) {
            inside += m.v[i] * f.v[i];
            any.v[i] = std::max(any.v[i], m.v[i]);
        }
        AoiAttention a{aoi.name, aoi.importance, 100.0 * inside / total, static_cast<std::size_t>(sum(m))};
        q.quality += a.importance * a.ap / 100.0;
        q.aois.push_back(a);
    }
    double covered = 0;
    for (std::size_t i = 0; i < any.size(); ++i) covered += any.v[i] * f.v[i];
    q.ap_outside = 100.0 * (total - covered) / total;
    return q;
}

void rank_by_quality(std::vector<RankedVisualization>& rows) {
    std::stable_sort(rows.begin(), rows.end(), [](const auto& a, const auto& b) { return a.quality.quality > b.quality.quality; });
    for (std::size_t i = 0; i < rows.size(); ++i)
        rows[i].rank = i > 0 && rows[i].quality.quality == rows[i - 1].quality.quality ? rows[i - 1].rank : static_cast<int>(i + 1);
}

std::string ranking_csv(const std::vector<RankedVisualization>& rows) {
    std::ostringstream s;
    s << "rank,image,fixations_used,participants";
    if (!rows.empty())
        for (const auto& a : rows[0].quality.aois) s << ",ap_" << a.name;
    s << ",ap_outside,Q\n";
    for (const auto& r : rows) {
        s << r.rank << ',' << r.image << ',' << r.fixations_used << ',' << r.participants;
        for (const auto& a : r.quality.aois) s << ',' << format(a.ap, 4);
        s << ',' << format(r.quality.ap_outside, 4) << ',' << format(r.quality.quality, 6) << '\n';
    }
    return s.str();
}

std::string ranking_markdown(const std::vector<RankedVisualization>& rows) {
    std::ostringstream s;
    s << "| rank | visualisation | fixations | participants |";
    std::size_t n = 0;
    if (!rows.empty())
        for (const auto& a : rows[0].quality.aois) {
            s << " ap " << a.name << " (w " << format(a.importance, 2) << ") |";
            ++n;
        }
    s << " ap outside | Q |\n|---|---|---|---|";
    for (std::size_t i = 0; i < n + 2; ++i) s << "---|";
    s << '\n';
    for (const auto& r : rows) {
        s << "| " << r.rank << " | " << r.image << " | " << r.fixations_used << " | " << r.participants << " |";
        for (const auto& a : r.quality.aois) s << ' ' << format(a.ap, 1) << "% |";
        s << ' ' << format(r.quality.ap_outside, 1) << "% | " << format(r.quality.quality, 3) << " |\n";
    }
    return s.str();
}

Map aoi_outlines(const std::vector<Aoi>& aois, int width, int height) {
    Map out(width, height);
    for (const auto& aoi : aois) {
        const Map inside = rasterize(aoi, width, height);
        const auto in = [&](int x, int y) { return x >= 0 && y >= 0 && x < width && y < height && inside.at(x, y) > 0; };
        for (int y = 0; y < height; ++y)
            for (int x = 0; x < width; ++x)
                if (in(x, y) && !(in(x - 1, y) && in(x + 1, y) && in(x, y - 1) && in(x, y + 1))) out.at(x, y) = 1;
    }
    return out;
}

}  // namespace vistf::attention
