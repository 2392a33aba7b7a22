#include "engine/io/dicomdir_tree.hpp"

#include <limits>
#include <unordered_map>

namespace vistf::io::dicomdir {

int record_level(std::string_view type) { return type == "PATIENT" ? 0 : type == "STUDY" ? 1 : type == "SERIES" ? 2 : 3; }

Tree tree_in_order(const std::vector<RecordLink>& records) {
    Tree t;
    t.children.resize(records.size());
    std::vector<std::size_t> stack;
    for (std::size_t i = 0; i < records.size(); ++i) {
        while (!stack.empty() && records[stack.back()].level >= records[i].level) stack.pop_back();
        (stack.empty() ? t.roots : t.children[stack.back()]).push_back(i);
        stack.push_back(i);
    }
    return t;
}

std::optional<Tree> tree_by_offsets(const std::vector<RecordLink>& records, std::uint32_t first_root, std::vector<std::string>& warnings,
                                    const std::string& name) {
    const std::size_t n = records.size();
    std::unordered_map<std::uint64_t, std::size_t> at;
    at.reserve(n);
    for (std::size_t i = 0; i < n; ++i) at.emplace(records[i].offset, i);
    auto index = [&](std::uint32_t offset) -> std::optional<std::size_t> {
        const auto it = at.find(offset);
        return it == at.end() ? std::nullopt : std::optional(it->second);
    };
    for (const RecordLink& r : records)
        for (std::uint32_t o : {r.next, r.lower})
            if (o != 0 && !index(o)) return std::nullopt;
    if (first_root != 0 && !index(first_root)) return std::nullopt;

    // parent[j]: the record that claimed j, kRoot for the roots' chain, kNone while unclaimed.
    // A chain claims records until one is claimed already (by an earlier chain, or by itself
    // where its offsets loop) or is the chain's owner: each step but a chain's last claims a
    // record, so linking takes time linear in the records, whatever the offsets. In a valid
    // index the chains do not overlap, and stopping loses nothing.
    constexpr std::size_t kNone = std::numeric_limits<std::size_t>::max(), kRoot = kNone - 1;
    std::vector<std::size_t> parent(n, kNone);
    auto claim_chain = [&](std::size_t first, std::size_t owner, std::vector<std::size_t>& out) {
        for (std::optional<std::size_t> j = first; j && parent[*j] == kNone && *j != owner; j = records[*j].next ? index(records[*j].next) : std::nullopt) {
            parent[*j] = owner;
            out.push_back(*j);
        }
    };
    Tree t;
    t.children.resize(n);
    for (std::size_t i = 0; i < n; ++i)
        if (records[i].lower) claim_chain(*index(records[i].lower), i, t.children[i]);
    if (n) claim_chain(first_root ? *index(first_root) : 0, kRoot, t.roots);
    std::size_t orphans = 0;
    for (std::size_t j = 0; j < n; ++j)
        if (parent[j] == kNone) {
            parent[j] = kRoot;
            t.roots.push_back(j);
            ++orphans;
        }
    if (orphans)
        warnings.push_back(name + ": " + std::to_string(orphans) + " of its " + std::to_string(n) +
                           " directory records are linked from no other record nor from the root's chain; they are read as top-level records");

    // Every record now has one parent; those no root reaches are in a loop of lower offsets.
    std::vector<bool> reached(n, false);
    std::vector<std::size_t> stack(t.roots.begin(), t.roots.end());
    std::size_t unreached = n;
    while (!stack.empty()) {
        const std::size_t i = stack.back();
        stack.pop_back();
        if (reached[i]) continue;
        reached[i] = true;
        --unreached;
        stack.insert(stack.end(), t.children[i].begin(), t.children[i].end());
    }
    if (unreached)
        warnings.push_back(name + ": " + std::to_string(unreached) + " of its " + std::to_string(n) +
                           " directory records are reached from no root: their lower-level offsets link them in a loop; they are left out");
    return t;
}

}  // namespace vistf::io::dicomdir
