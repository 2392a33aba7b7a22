#include "compute/cluster/cluster_outputs.hpp"

#include "compute/cluster/cluster_images.hpp"
#include "compute/cluster/overview.hpp"
#include "engine/render/gpu_renderer.hpp"
#include "engine/render/plot.hpp"

namespace vistf {

std::vector<std::pair<std::string, RgbaImage>> session_pictures(const ClusterResult& r, int m, const std::string& session_name) {
    SomLevelPictures pictures = som_level_pictures(r, m, session_name + ": " + std::to_string(r.centres.k) + " clusters over " +
                                                             std::to_string(r.background.foreground_voxels) + " non-background voxels");
    std::vector<std::pair<std::string, RgbaImage>> out;
    out.emplace_back("_umatrix.png", std::move(pictures.u_matrix));
    out.emplace_back("_som.png", std::move(pictures.som));
    out.emplace_back("_legend.png", std::move(pictures.legend));
    out.emplace_back("_som_convergence.png", line_plot({{r.training.quantization_per_epoch, {0.1f, 0.3f, 0.8f}, "quantisation error"}}, 520, 280, 0, 0,
                                                       {"SOM training", "epoch", "mean distance to the BMU"}));
    return out;
}

RgbaImage render_label_view(const gpu::Context& ctx, const Volume& volume, const std::function<LabelHook(double step)>& make_hook,
                            std::array<std::uint32_t, 2> size, const CameraSpec& camera) {
    RenderSettings s;
    s.width = size[0];
    s.height = size[1];
    VolumeRenderData vol = prepare_volume(volume);
    vol.labels = make_hook(s.step);
    return render_clusters(ctx, vol, s, camera);
}

}  // namespace vistf
