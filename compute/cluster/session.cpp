#include "compute/cluster/session.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

#include <nlohmann/json.hpp>

#include "engine/io/bytes.hpp"
#include "engine/util/atomic_file.hpp"
#include "engine/util/errors.hpp"
#include "engine/util/json_fields.hpp"

namespace vistf {

namespace {

constexpr char kSomMagic[8] = {'V', 'S', 'O', 'M', '1', 0, 0, 0};
constexpr char kIdsMagic[8] = {'V', 'I', 'D', 'S', '1', 0, 0, 0};

template <class T>
void put(std::vector<std::byte>& out, const T* p, std::size_t n) {
    const auto* b = reinterpret_cast<const std::byte*>(p);
    out.insert(out.end(), b, b + n * sizeof(T));
}

// Reads sidecar fields in order, each checked against what is left.
struct Reader {
    const std::vector<std::byte>& bytes;
    const std::string& name;
    std::size_t at = 0;
    template <class T>
    void get(T* p, std::size_t n, const char* what) {
        if (n > (bytes.size() - at) / sizeof(T)) throw InputError(name + ": truncated (" + what + ")");
        std::memcpy(p, bytes.data() + at, n * sizeof(T));
        at += n * sizeof(T);
    }
    void magic(const char (&m)[8]) {
        char got[8];
        get(got, 8, "header");
        if (std::memcmp(got, m, 8) != 0) throw InputError(name + ": not a vistf session sidecar (wrong header)");
    }
    void end() const {
        if (at != bytes.size()) throw InputError(name + ": " + std::to_string(bytes.size() - at) + " unexpected bytes at the end");
    }
};

nlohmann::json rgb_json(const std::array<float, 3>& c) { return {c[0], c[1], c[2]}; }

using Fields = JsonFields;

std::array<float, 3> rgb_from(const Fields& f, const char* key) {
    const auto v = f.numbers(key, 3);
    for (const double c : v)
        if (c < 0 || c > 1) throw InputError(f.name + ": \"" + key + "\" colours must be in [0, 1]");
    return {static_cast<float>(v[0]), static_cast<float>(v[1]), static_cast<float>(v[2])};
}

std::vector<int> cluster_list(const Fields& f, const char* key, int k) {
    const auto& v = f.at(key);
    if (!v.is_array()) throw InputError(f.name + ": \"" + key + "\" must be an array of cluster ids");
    std::vector<int> out;
    for (const auto& x : v) {
        if (!x.is_number_unsigned() || x.get<std::uint64_t>() < 1 || x.get<std::uint64_t>() > static_cast<std::uint64_t>(k))
            throw InputError(f.name + ": \"" + key + "\" holds a cluster id outside 1.." + std::to_string(k));
        out.push_back(static_cast<int>(x.get<std::uint64_t>()) - 1);
    }
    return out;
}

}  // namespace

ClusterSession make_session(const ClusterResult& r, const ClusterParams& p, const std::string& input, const std::array<std::size_t, 3>& dims,
                            const std::vector<ClusterStyle>& overview) {
    ClusterSession s;
    s.dims = dims;
    // Empty for a volume made in memory (the Python module's Volume(array)): it has no file.
    s.input = input.empty() ? std::string() : std::filesystem::absolute(input).lexically_normal().string();
    s.features = p.features;
    s.normalization = r.normalization;
    s.background_rule = r.background.rule;
    s.background_threshold = r.background.threshold;
    s.nonbackground_voxels = r.background.foreground_voxels;
    s.som = r.training.som;
    s.hits = r.training.hits;
    s.neuron_cluster = r.neuron_cluster;
    s.centres = r.centres;
    s.clusters = r.clusters;
    s.overview = overview;
    s.ids = r.ids;
    s.seed = p.seed;
    return s;
}

std::filesystem::path session_som_path(const std::filesystem::path& session) {
    return session.parent_path() / (session.stem().string() + ".som.bin");
}
std::filesystem::path session_ids_path(const std::filesystem::path& session) {
    return session.parent_path() / (session.stem().string() + ".ids.bin");
}

void save_session(const std::filesystem::path& path, const ClusterSession& s) {
    const std::size_t neurons = static_cast<std::size_t>(s.som.size) * s.som.size;
    std::vector<std::byte> som;
    put(som, kSomMagic, 8);
    const std::uint32_t shape[2] = {static_cast<std::uint32_t>(s.som.size), static_cast<std::uint32_t>(s.som.dims)};
    put(som, shape, 2);
    put(som, s.som.weights.data(), s.som.weights.size());
    put(som, s.hits.data(), neurons);
    put(som, s.neuron_cluster.data(), neurons);
    std::vector<std::byte> ids;
    put(ids, kIdsMagic, 8);
    const std::uint64_t dims[3] = {s.dims[0], s.dims[1], s.dims[2]};
    put(ids, dims, 3);
    put(ids, s.ids.data(), s.ids.size());

    nlohmann::json j;
    j["format"] = kClusterSessionFormat;
    j["version"] = 1;
    j["input"] = s.input;
    j["dims"] = {s.dims[0], s.dims[1], s.dims[2]};
    j["seed"] = s.seed;
    std::vector<std::string> names;
    for (const auto f : s.features.features) names.push_back(feature_name(f));
    j["features"] = names;
    j["neighbourhood"] = s.features.neighbourhood;
    j["entropy_bins"] = s.features.entropy_bins;
    j["normalization"] = {{"kind", s.normalization.kind}, {"offset", s.normalization.offset}, {"scale", s.normalization.scale}};
    j["background"] = {{"rule", s.background_rule}, {"threshold", std::isfinite(s.background_threshold) ? s.background_threshold : -1e300},
                       {"nonbackground_voxels", s.nonbackground_voxels}};
    j["som"] = {{"size", s.som.size}, {"dims", s.som.dims}, {"file", session_som_path(path).filename().string()}};
    j["ids_file"] = session_ids_path(path).filename().string();
    auto& clusters = j["clusters"] = nlohmann::json::array();
    for (int i = 0; i < s.centres.k; ++i)
        clusters.push_back({{"id", i + 1},
                            {"centre", std::vector<float>(s.centres.centre(i), s.centres.centre(i) + s.centres.dims)},
                            {"weight", s.centres.weights[i]},
                            {"voxels", s.clusters[i].voxels},
                            {"mean_intensity", s.clusters[i].mean_intensity},
                            {"mean_gradient", s.clusters[i].mean_gradient},
                            {"color", rgb_json(s.overview[i].rgb)},
                            {"opacity", s.overview[i].opacity}});
    auto& structures = j["structures"] = nlohmann::json::array();
    for (const auto& st : s.structures) {
        std::vector<int> ids1;
        for (const int c : st.clusters) ids1.push_back(c + 1);
        structures.push_back({{"name", st.name}, {"clusters", ids1}, {"color", rgb_json(st.rgb)}, {"opacity", st.opacity}});
    }
    write_file_atomically(session_som_path(path), std::span<const std::byte>(som));
    write_file_atomically(session_ids_path(path), std::span<const std::byte>(ids));
    write_file_atomically(path, j.dump(1) + "\n");
}

namespace {

// The session's JSON, checked to be a session (its format) before anything else is read:
// a volume given by mistake is named as no session, not as one missing its sidecars.
nlohmann::json session_json(const std::string& text, const std::string& name) {
    nlohmann::json j;
    try {
        j = nlohmann::json::parse(text);
    } catch (const nlohmann::json::exception& e) {
        throw InputError(name + ": not a vistf cluster session (not valid JSON: " + e.what() + "; `vistf cluster` writes sessions)");
    }
    if (!j.is_object() || !j.contains("format") || !j["format"].is_string() || j["format"] != kClusterSessionFormat)
        throw InputError(name + ": not a vistf cluster session (no \"format\": \"" + kClusterSessionFormat + "\"; `vistf cluster` writes sessions)");
    return j;
}

ClusterSession session_from_json(const nlohmann::json& j, const std::vector<std::byte>& som_bytes, const std::vector<std::byte>& ids_bytes,
                                 const std::string& name) {
    const Fields f{j, name};
    if (f.count("version", 1000) != 1) throw InputError(name + ": session version " + j["version"].dump() + " is not supported (1 is)");
    ClusterSession s;
    s.input = f.text("input");
    const auto dims = f.numbers("dims", 3);
    for (int k = 0; k < 3; ++k) {
        if (dims[k] < 1 || dims[k] > 65536 || dims[k] != std::floor(dims[k])) throw InputError(name + ": \"dims\" must be integers in 1..65536");
        s.dims[k] = static_cast<std::size_t>(dims[k]);
    }
    s.seed = static_cast<std::uint32_t>(f.count("seed", 0xffffffffull));
    const auto& feature_names = f.at("features");
    if (!feature_names.is_array() || !std::all_of(feature_names.begin(), feature_names.end(), [](const auto& x) { return x.is_string(); }))
        throw InputError(name + ": \"features\" must be an array of names");
    std::string list;
    for (const auto& x : feature_names) list += (list.empty() ? "" : ",") + x.get<std::string>();
    try {
        s.features.features = parse_features(list);
        s.features.neighbourhood = static_cast<int>(f.count("neighbourhood", 15));
        s.features.entropy_bins = static_cast<int>(f.count("entropy_bins", 64));
        validate(s.features);
    } catch (const InvalidParameter& e) {
        throw InputError(name + ": " + e.what());
    }
    const std::size_t dims_f = s.features.features.size();
    const Fields norm{f.at("normalization"), name};
    s.normalization.kind = norm.text("kind");
    if (s.normalization.kind != "zscore" && s.normalization.kind != "minmax") throw InputError(name + ": normalization kind must be zscore or minmax");
    s.normalization.offset = norm.numbers("offset", dims_f);
    s.normalization.scale = norm.numbers("scale", dims_f);
    for (const double sc : s.normalization.scale)
        if (!(sc > 0)) throw InputError(name + ": normalization scales must be positive");
    const Fields bg{f.at("background"), name};
    s.background_rule = bg.text("rule");
    s.background_threshold = bg.number("threshold");
    s.nonbackground_voxels = bg.count("nonbackground_voxels", s.dims[0] * s.dims[1] * s.dims[2]);
    const Fields som{f.at("som"), name};
    s.som.size = static_cast<int>(som.count("size", 1024));
    s.som.dims = static_cast<int>(som.count("dims", 8));
    if (s.som.size < 2 || static_cast<std::size_t>(s.som.dims) != dims_f) throw InputError(name + ": \"som\" size must be 2..1024 and its dims the feature count");

    const auto& cl = f.at("clusters");
    if (!cl.is_array() || cl.empty() || cl.size() > kMaxClusters) throw InputError(name + ": \"clusters\" must be an array of 1.." + std::to_string(kMaxClusters));
    const int k = static_cast<int>(cl.size());
    s.centres.k = k;
    s.centres.dims = s.som.dims;
    for (int i = 0; i < k; ++i) {
        const Fields c{cl[static_cast<std::size_t>(i)], name};
        if (c.count("id", kMaxClusters) != static_cast<std::size_t>(i + 1)) throw InputError(name + ": clusters must be listed by id 1.." + std::to_string(k));
        for (const double x : c.numbers("centre", dims_f)) s.centres.values.push_back(static_cast<float>(x));
        const double w = c.number("weight");
        if (!(w > 0) || w > 1e6) throw InputError(name + ": cluster weights must be in (0, 1e6]");
        s.centres.weights.push_back(static_cast<float>(w));
        s.clusters.push_back({c.count("voxels", s.nonbackground_voxels), c.number("mean_intensity"), c.number("mean_gradient")});
        const double o = c.number("opacity");
        if (o < 0 || o > 1) throw InputError(name + ": cluster opacities must be in [0, 1]");
        s.overview.push_back({rgb_from(c, "color"), static_cast<float>(o)});
    }
    const auto& st = f.at("structures");
    if (!st.is_array()) throw InputError(name + ": \"structures\" must be an array");
    for (const auto& x : st) {
        const Fields sf{x, name};
        Structure one;
        one.name = sf.text("name");
        one.clusters = cluster_list(sf, "clusters", k);
        one.rgb = rgb_from(sf, "color");
        const double o = sf.number("opacity");
        if (o < 0 || o > 1) throw InputError(name + ": structure opacities must be in [0, 1]");
        one.opacity = static_cast<float>(o);
        s.structures.push_back(std::move(one));
    }

    const std::string som_name = name + " (" + f.at("som").value("file", std::string("som sidecar")) + ")";
    Reader rs{som_bytes, som_name};
    rs.magic(kSomMagic);
    std::uint32_t shape[2];
    rs.get(shape, 2, "shape");
    if (shape[0] != static_cast<std::uint32_t>(s.som.size) || shape[1] != static_cast<std::uint32_t>(s.som.dims))
        throw InputError(som_name + ": its map is " + std::to_string(shape[0]) + "x" + std::to_string(shape[0]) + "x" + std::to_string(shape[1]) +
                         ", the session's " + std::to_string(s.som.size) + "x" + std::to_string(s.som.size) + "x" + std::to_string(s.som.dims));
    const std::size_t neurons = static_cast<std::size_t>(s.som.size) * s.som.size;
    // Sizes are checked against the bytes there before anything is allocated for them.
    if (som_bytes.size() < 16 + neurons * (s.som.dims + 2) * 4) throw InputError(som_name + ": truncated (" + std::to_string(som_bytes.size()) + " bytes for a " +
                                                                                   std::to_string(s.som.size) + "x" + std::to_string(s.som.size) + " map)");
    s.som.weights.resize(neurons * s.som.dims);
    rs.get(s.som.weights.data(), s.som.weights.size(), "weights");
    for (const float w : s.som.weights)
        if (!std::isfinite(w)) throw InputError(som_name + ": non-finite SOM weights");
    s.hits.resize(neurons);
    rs.get(s.hits.data(), neurons, "hits");
    s.neuron_cluster.resize(neurons);
    rs.get(s.neuron_cluster.data(), neurons, "neuron clusters");
    for (const int c : s.neuron_cluster)
        if (c < -1 || c >= k) throw InputError(som_name + ": a neuron's cluster is outside 0.." + std::to_string(k - 1));
    rs.end();

    const std::string ids_name = name + " (" + f.text("ids_file") + ")";
    Reader ri{ids_bytes, ids_name};
    ri.magic(kIdsMagic);
    std::uint64_t d[3];
    ri.get(d, 3, "dims");
    if (d[0] != s.dims[0] || d[1] != s.dims[1] || d[2] != s.dims[2]) throw InputError(ids_name + ": its grid differs from the session's dims");
    const std::size_t voxels = s.dims[0] * s.dims[1] * s.dims[2];
    if ((ids_bytes.size() - ri.at) / 2 < voxels) throw InputError(ids_name + ": truncated (" + std::to_string(ids_bytes.size()) + " bytes for " + std::to_string(voxels) + " voxels)");
    s.ids.resize(voxels);
    ri.get(s.ids.data(), s.ids.size(), "cluster ids");
    for (const std::uint16_t id : s.ids)
        if (id > k) throw InputError(ids_name + ": a voxel's cluster id exceeds " + std::to_string(k));
    ri.end();
    return s;
}

}  // namespace

ClusterSession parse_session(const std::string& text, const std::vector<std::byte>& som_bytes, const std::vector<std::byte>& ids_bytes,
                             const std::string& name) {
    return session_from_json(session_json(text, name), som_bytes, ids_bytes, name);
}

ClusterSession load_session(const std::filesystem::path& path) {
    const io::Bytes json = io::read_file(path);
    const nlohmann::json j = session_json(std::string(io::as_text(json)), path.string());
    const auto sidecar = [&](const std::filesystem::path& p) {
        if (!std::filesystem::exists(p)) throw InputError(path.string() + ": its sidecar " + p.string() + " is missing");
        return io::read_file(p);
    };
    return session_from_json(j, sidecar(session_som_path(path)), sidecar(session_ids_path(path)), path.string());
}

std::vector<std::uint32_t> session_voxels(const ClusterSession& s) {
    std::vector<std::uint32_t> v;
    for (std::size_t i = 0; i < s.ids.size(); ++i)
        if (s.ids[i] > 0) v.push_back(static_cast<std::uint32_t>(i));
    return v;
}

}  // namespace vistf
