// The viewer's scene and jobs without a window, on lavapipe: what a job on another thread reads
// must not change while the window goes on editing what it shows (issue 32, defect 1).
#include <gtest/gtest.h>

#include "engine/tf/presets.hpp"
#include "tests/support/gpu_env.hpp"
#include "tests/support/paths.hpp"
#include "ui/viewer/scene.hpp"

namespace vistf::viewer {
namespace {

class ViewerScene : public test::GpuTest {};

LabelHook every_voxel_red(std::size_t voxels) {
    LabelHook h;
    h.ids.assign(voxels, 1);
    h.rgba = {{0, 0, 0, 0}, {1, 0, 0, 1}};
    return h;
}

// The auto-TF job holds shared_render_data() while the user toggles clusters or moves the
// rules' k: those edits must leave the job's data as it was (they used to assign its label
// and multiplier fields in place, under the worker's upload).
TEST_F(ViewerScene, HookEditsLeaveWhatAJobReadsUntouched) {
    Scene scene(ctx());
    scene.set_tf(*find_preset("mr-head"));
    scene.open(test::corpus("good/le.nii").string());
    const std::shared_ptr<const VolumeRenderData> job = scene.shared_render_data();
    const std::size_t voxels = scene.volume().voxel_count();
    CameraSpec camera;
    const Pixels plain = scene.render(camera, 32, 32, 1);

    scene.set_labels(every_voxel_red(voxels));
    scene.set_opacity_multiplier(std::vector<float>(voxels, 0.5f));
    EXPECT_FALSE(job->labels.has_value()) << "the job's data gained the view's labels";
    EXPECT_FALSE(job->opacity_multiplier.has_value()) << "the job's data gained the view's multiplier";
    EXPECT_EQ(scene.shared_render_data(), job) << "a hook edit needs no new preparation";
    const Pixels labelled = scene.render(camera, 32, 32, 1);
    EXPECT_NE(labelled.rgba, plain.rgba) << "the view shows its hooks";

    scene.set_labels(std::nullopt);
    scene.set_opacity_multiplier(std::nullopt);
    EXPECT_EQ(scene.render(camera, 32, 32, 1).rgba, plain.rgba) << "and drops them again";
}

}  // namespace
}  // namespace vistf::viewer
