#pragma once
// A clustering session: what `vistf cluster` learnt and `vistf structures` (and the viewer)
// reopen without retraining. SESSION.json holds the parameters, the features' normalisation,
// the clusters (centres, weights, summaries, overview styles) and the saved structures; two
// binary sidecars beside it hold the SOM (weights, hits, neuron clusters: SESSION.som.bin)
// and the cluster-id volume (SESSION.ids.bin). Every field is checked on loading: a
// truncated or inconsistent session is an InputError naming the file.
#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "compute/cluster/overview.hpp"
#include "compute/cluster/two_level.hpp"

namespace vistf {

/// SESSION.json's "format" field.
inline constexpr const char* kClusterSessionFormat = "vistf-cluster-session";

/// A named set of clusters (0-based) shown in one colour and opacity.
struct Structure {
    std::string name;
    std::vector<int> clusters;
    std::array<float, 3> rgb{1, 1, 1};
    float opacity = 0.2f;
};

struct ClusterSession {
    std::string input;                 ///< the volume, as an absolute path; empty for one made in memory
    std::array<std::size_t, 3> dims{};
    FeatureParams features;
    FeatureNormalization normalization;
    std::string background_rule;
    double background_threshold = 0;
    std::size_t nonbackground_voxels = 0;
    Som som;
    std::vector<std::uint32_t> hits;
    std::vector<int> neuron_cluster;
    ClusterCentres centres;
    std::vector<ClusterSummary> clusters;
    std::vector<ClusterStyle> overview;
    std::vector<std::uint16_t> ids;    ///< per voxel: 0 background, else cluster + 1
    std::vector<Structure> structures;
    std::uint32_t seed = 0;
};

ClusterSession make_session(const ClusterResult& result, const ClusterParams& params, const std::string& input,
                            const std::array<std::size_t, 3>& dims, const std::vector<ClusterStyle>& overview);

/// The sidecars' paths for a session file.
std::filesystem::path session_som_path(const std::filesystem::path& session);
std::filesystem::path session_ids_path(const std::filesystem::path& session);

/// Writes the sidecars, then the JSON, each atomically.
void save_session(const std::filesystem::path& path, const ClusterSession& session);
/// Parses a session from its JSON text and sidecar bytes (the fuzz target's entry).
ClusterSession parse_session(const std::string& json_text, const std::vector<std::byte>& som_bytes, const std::vector<std::byte>& ids_bytes,
                             const std::string& name);
ClusterSession load_session(const std::filesystem::path& path);

/// Voxels of the session's non-background (ids > 0), ascending, and their current clusters.
std::vector<std::uint32_t> session_voxels(const ClusterSession& session);

}  // namespace vistf
