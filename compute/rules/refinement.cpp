#include "compute/rules/refinement.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "compute/rules/growing_components.hpp"
#include "engine/util/errors.hpp"

namespace vistf {

namespace {

constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();

struct UnionFind {
    std::vector<std::uint32_t> parent;
    std::uint32_t find(std::uint32_t a) {
        while (parent[a] != a) a = parent[a] = parent[parent[a]];
        return a;
    }
    void join(std::uint32_t a, std::uint32_t b) {
        a = find(a);
        b = find(b);
        if (a != b) parent[std::max(a, b)] = std::min(a, b);
    }
};

std::vector<std::uint8_t> labelled_slice_mask(const std::array<std::size_t, 3>& dims, const SliceLabels& l) {
    std::vector<std::uint8_t> where(dims[0] * dims[1] * dims[2], 0);
    for (const auto i : slice_voxels(dims, l.axis, l.slices)) where[i] = 1;
    return where;
}

// The voxels i with key(i) < buckets, grouped by key, ascending within each group.
template <class Key>
std::vector<std::vector<std::uint32_t>> group_voxels(std::size_t n, std::size_t buckets, Key key) {
    std::vector<std::vector<std::uint32_t>> groups(buckets);
    for (std::size_t i = 0; i < n; ++i) {
        const auto k = static_cast<std::size_t>(key(i));
        if (k < buckets) groups[k].push_back(static_cast<std::uint32_t>(i));
    }
    return groups;
}

std::vector<std::uint8_t> labelled_targets(const std::array<std::size_t, 3>& dims, const SliceLabels& l) {
    std::vector<std::uint8_t> t(dims[0] * dims[1] * dims[2], 0);
    for (const auto i : slice_voxels(dims, l.axis, l.slices)) t[i] = l.target[i];
    return t;
}

}  // namespace

std::vector<std::uint32_t> slice_component_ranks(const std::vector<std::uint8_t>& counts, const std::array<std::size_t, 3>& dims, int axis) {
    std::vector<std::uint32_t> rank(counts.size(), kNone);
    const auto [w, h] = slice_extent(dims, axis);
    std::vector<std::uint32_t> comp(w * h);
    UnionFind uf;
    uf.parent.resize(w * h);
    for (std::size_t k = 0; k < dims[axis]; ++k) {
        std::iota(uf.parent.begin(), uf.parent.end(), 0u);
        auto at = [&](std::size_t c, std::size_t r) { return counts[slice_voxel(dims, axis, k, c, r)]; };
        bool any = false;
        for (std::size_t r = 0; r < h; ++r)
            for (std::size_t c = 0; c < w; ++c) {
                if (!at(c, r)) continue;
                any = true;
                const auto p = static_cast<std::uint32_t>(r * w + c);
                if (c > 0 && at(c - 1, r)) uf.join(p, p - 1);
                if (r > 0 && at(c, r - 1)) uf.join(p, static_cast<std::uint32_t>(p - w));
            }
        if (!any) continue;
        std::vector<double> weight(w * h, 0);
        for (std::size_t r = 0; r < h; ++r)
            for (std::size_t c = 0; c < w; ++c)
                if (at(c, r)) weight[uf.find(static_cast<std::uint32_t>(r * w + c))] += at(c, r);
        std::vector<std::uint32_t> roots;
        for (std::uint32_t p = 0; p < w * h; ++p)
            if (weight[p] > 0) roots.push_back(p);
        std::stable_sort(roots.begin(), roots.end(), [&](std::uint32_t a, std::uint32_t b) { return weight[a] > weight[b]; });
        for (std::uint32_t q = 0; q < roots.size(); ++q) comp[roots[q]] = q;
        for (std::size_t r = 0; r < h; ++r)
            for (std::size_t c = 0; c < w; ++c)
                if (at(c, r)) rank[slice_voxel(dims, axis, k, c, r)] = comp[uf.find(static_cast<std::uint32_t>(r * w + c))];
    }
    return rank;
}

std::vector<std::uint8_t> pick_component(const std::vector<std::uint8_t>& mask, const std::array<std::size_t, 3>& dims, const std::vector<std::uint8_t>& target) {
    const std::size_t nx = dims[0], ny = dims[1], n = mask.size();
    UnionFind uf;
    uf.parent.resize(n);
    std::iota(uf.parent.begin(), uf.parent.end(), 0u);
    for (std::size_t i = 0; i < n; ++i) {
        if (!mask[i]) continue;
        const std::size_t x = i % nx, y = (i / nx) % ny, z = i / (nx * ny);
        const auto p = static_cast<std::uint32_t>(i);
        if (x > 0 && mask[i - 1]) uf.join(p, p - 1);
        if (y > 0 && mask[i - nx]) uf.join(p, static_cast<std::uint32_t>(i - nx));
        if (z > 0 && mask[i - nx * ny]) uf.join(p, static_cast<std::uint32_t>(i - nx * ny));
    }
    std::vector<std::uint32_t> size(n, 0), overlap(target.empty() ? 0 : n, 0);
    for (std::size_t i = 0; i < n; ++i)
        if (mask[i]) {
            const auto r = uf.find(static_cast<std::uint32_t>(i));
            ++size[r];
            if (!target.empty() && target[i]) ++overlap[r];
        }
    std::uint32_t best = kNone;
    for (std::uint32_t r = 0; r < n; ++r) {
        if (!size[r]) continue;
        if (best == kNone) {
            best = r;
            continue;
        }
        const std::uint32_t ob = target.empty() ? 0 : overlap[best], orr = target.empty() ? 0 : overlap[r];
        if (orr > ob || (orr == ob && size[r] > size[best])) best = r;
    }
    std::vector<std::uint8_t> out(n, 0);
    if (best == kNone) return out;
    for (std::size_t i = 0; i < n; ++i)
        if (mask[i] && uf.find(static_cast<std::uint32_t>(i)) == best) out[i] = 1;
    return out;
}

Agreement agreement(const std::vector<std::uint8_t>& predicted, const std::vector<std::uint8_t>& truth, const std::vector<std::uint8_t>& where) {
    Agreement a;
    for (std::size_t i = 0; i < predicted.size(); ++i) {
        if (!where.empty() && !where[i]) continue;
        const bool p = predicted[i] != 0, t = truth[i] != 0;
        a.predicted += p;
        a.truth += t;
        a.overlap += p && t;
    }
    const double o = static_cast<double>(a.overlap);
    a.dice = a.predicted + a.truth > 0 ? 2 * o / static_cast<double>(a.predicted + a.truth) : 0;
    a.precision = a.predicted > 0 ? o / static_cast<double>(a.predicted) : 0;
    a.recall = a.truth > 0 ? o / static_cast<double>(a.truth) : 0;
    return a;
}

RefineMode parse_refine_mode(const std::string& name) {
    for (const RefineMode m : {RefineMode::from_template, RefineMode::thesis, RefineMode::learned})
        if (name == refine_mode_name(m)) return m;
    throw OptionError("{refine} must be template, thesis or learned, got \"" + literal_in_option_words(name) + "\"");
}

const char* refine_mode_name(RefineMode mode) {
    switch (mode) {
        case RefineMode::from_template: return "template";
        case RefineMode::thesis: return "thesis";
        case RefineMode::learned: return "learned";
    }
    return "?";
}

RefineResult refine_counts(const std::vector<std::uint8_t>& counts, const std::array<std::size_t, 3>& dims, const SliceLabels* labels,
                           const std::vector<std::uint8_t>& background, const RefineParams& p) {
    if (p.max_sel2d < 1 || p.max_sel2d > 1000) throw InvalidParameter("max-sel2d", p.max_sel2d, "1..1000");
    const std::size_t n = counts.size();
    std::vector<std::uint8_t> c = counts;
    for (std::size_t i = 0; i < n; ++i)
        if (!background.empty() && background[i]) c[i] = 0;
    std::vector<std::uint8_t> target, where;
    if (labels) {
        target = labelled_targets(dims, *labels);
        where = labelled_slice_mask(dims, *labels);
    }
    auto thresholded = [&](int t) {
        std::vector<std::uint8_t> out(n);
        for (std::size_t i = 0; i < n; ++i) out[i] = c[i] >= t ? c[i] : 0;
        return out;
    };
    auto select = [&](const std::vector<std::uint8_t>& th, const std::vector<std::uint32_t>& rank, int sel) {
        std::vector<std::uint8_t> out(n);
        for (std::size_t i = 0; i < n; ++i) out[i] = th[i] && (sel == 0 || rank[i] < static_cast<std::uint32_t>(sel)) ? th[i] : 0;
        return out;
    };
    auto dice_on_slices = [&](const std::vector<std::uint8_t>& picked) { return agreement(picked, target, where).dice; };
    // The same Dice, of the component a growing mask picks: the target lies on the slices.
    const auto truth_on_slices = static_cast<std::size_t>(std::count(target.begin(), target.end(), 1));
    auto slice_dice = [&](const GrowingComponents::Stats& s) {
        const std::size_t sum = s.on_slices + truth_on_slices;
        return sum > 0 ? 2 * static_cast<double>(s.overlap) / static_cast<double>(sum) : 0.0;
    };

    RefineResult r;
    if (p.mode == RefineMode::from_template) {
        if (!p.threshold || !p.sel2d) throw std::invalid_argument("refine_counts: from_template needs a threshold and n_sel2D");
        r.threshold = std::max(*p.threshold, 1);
        r.sel2d = *p.sel2d;
    } else if (p.mode == RefineMode::learned) {
        if (!labels) throw UsageError("--refine learned needs --labels and --slices to learn from");
        int t_max = 0;
        for (std::size_t i = 0; i < n; ++i)
            if (target[i]) t_max = std::max<int>(t_max, c[i]);
        // Dice at each threshold, every 2-D component kept: the mask c >= t grows as t falls.
        const int top = std::max(t_max, 1);
        const auto by_count = group_voxels(n, 256, [&](std::size_t i) { return c[i] ? std::size_t{c[i]} : std::size_t{256}; });  // 0 is never in a mask
        std::vector<double> dice_at(static_cast<std::size_t>(top) + 1, 0);
        {
            GrowingComponents grown(dims, target, where);
            for (int v = 255; v >= 1; --v) {
                for (const auto i : by_count[static_cast<std::size_t>(v)]) grown.add(i);
                if (v <= top) dice_at[static_cast<std::size_t>(v)] = slice_dice(grown.best());
            }
        }
        double best = -1;
        for (int t = 1; t <= top; ++t)
            if (dice_at[static_cast<std::size_t>(t)] > best) {
                best = dice_at[static_cast<std::size_t>(t)];
                r.threshold = t;
            }
        const auto th = thresholded(r.threshold);
        const auto rank = slice_component_ranks(th, dims, labels->axis);
        // The fewest components per slice that reach the best Dice; all of them only when
        // that is strictly better (ties go to the more conservative choice).
        const auto by_rank = group_voxels(n, static_cast<std::size_t>(p.max_sel2d), [&](std::size_t i) { return rank[i]; });
        GrowingComponents grown(dims, target, where);
        double best_sel = -1;
        for (int sel = 1; sel <= p.max_sel2d; ++sel) {
            for (const auto i : by_rank[static_cast<std::size_t>(sel - 1)]) grown.add(i);
            const double d = slice_dice(grown.best());
            if (d > best_sel) {
                best_sel = d;
                r.sel2d = sel;
            }
        }
        if (best > best_sel) r.sel2d = 0;
    } else {
        if (labels) {
            double sum = 0;
            std::size_t m = 0;
            for (std::size_t i = 0; i < n; ++i)
                if (target[i]) {
                    sum += counts[i];
                    ++m;
                }
            r.threshold = static_cast<int>(std::lround(m ? sum / static_cast<double>(m) : 0));
        } else {
            if (!p.threshold) throw std::invalid_argument("refine_counts: a threshold is needed without labels");
            r.threshold = *p.threshold;
        }
        r.threshold = std::max(r.threshold, 1);
        const auto th = thresholded(r.threshold);
        const auto rank = slice_component_ranks(th, dims, labels ? labels->axis : p.axis);
        const auto by_rank = group_voxels(n, static_cast<std::size_t>(p.max_sel2d), [&](std::size_t i) { return rank[i]; });
        GrowingComponents grown(dims, target, where);
        int unchanged = 0;
        r.sel2d = p.max_sel2d;
        for (int sel = 1; sel <= p.max_sel2d; ++sel) {
            for (const auto i : by_rank[static_cast<std::size_t>(sel - 1)]) grown.add(i);
            const std::size_t size = grown.best().size;
            if (!r.sel2d_trace.empty()) {
                const std::size_t prev = r.sel2d_trace.back();
                if (size > 2 * prev && prev > 0) {
                    r.sel2d_trace.push_back(size);
                    r.sel2d = sel - 1;
                    break;
                }
                unchanged = size == prev ? unchanged + 1 : 0;
            }
            r.sel2d_trace.push_back(size);
            if (unchanged == 3) {
                r.sel2d = sel;
                break;
            }
        }
    }
    r.thresholded = thresholded(r.threshold);
    const auto rank = slice_component_ranks(r.thresholded, dims, labels ? labels->axis : p.axis);
    r.selected2d = select(r.thresholded, rank, r.sel2d);
    const auto picked = pick_component(r.selected2d, dims, target);
    r.refined.assign(n, 0);
    for (std::size_t i = 0; i < n; ++i)
        if (picked[i]) r.refined[i] = r.selected2d[i];
    if (labels) r.labelled_dice = dice_on_slices(picked);
    return r;
}

}  // namespace vistf
