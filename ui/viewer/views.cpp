// The 3-D view's coarse and full frames, the slices, the panels' pictures
// and the mouse on the views.
#include "ui/viewer/viewer_app.hpp"

#include <algorithm>

#include "engine/render/image_io.hpp"
#include "ui/viewer/camera_control.hpp"
#include "ui/viewer/slice_fit.hpp"

namespace vistf::viewer {

void App::apply_drag(const std::string& button, double dx, double dy, double view_height) {
    if (button == "left") orbit(state_.camera, dx, dy);
    else if (button == "right") zoom(state_.camera, -dy / 40.0);
    else pan(state_.camera, dx, dy, view_height);
    camera_changed();
}

void App::handle_mouse(const Layout& l) {
    ImGuiIO& io = ImGui::GetIO();
    if (io.WantCaptureMouse) return;
    if (state_.rules_tab_open && io.MouseDown[0]) {
        RulesView& rv = state_.rules;
        const bool erase = rv.erase;
        rv.erase = erase || io.KeyShift;
        paint_at(io.MousePos.x, io.MousePos.y);
        rv.erase = erase;
    }
    if (!l.view.contains(io.MousePos.x, io.MousePos.y)) return;
    const double dx = io.MouseDelta.x, dy = io.MouseDelta.y;
    if (io.MouseWheel != 0) {
        zoom(state_.camera, io.MouseWheel);
        camera_changed();
    }
    if (dx == 0 && dy == 0) return;
    if (io.MouseDown[0] && io.KeyShift) apply_drag("middle", dx, dy, l.view.height);
    else if (io.MouseDown[0]) apply_drag("left", dx, dy, l.view.height);
    else if (io.MouseDown[1]) apply_drag("right", dx, dy, l.view.height);
    else if (io.MouseDown[2]) apply_drag("middle", dx, dy, l.view.height);
}

bool App::paint_at(double x, double y) {
    RulesView& rv = state_.rules;
    const Layout& l = shown_layout_;
    if (!scene_->has_volume() || !l.show_slices) return false;
    const Rect& r = l.slices[static_cast<std::size_t>(2 - rv.axis)];  // axial, coronal, sagittal from the left
    if (!r.contains(x, y)) return false;
    const Volume& v = scene_->volume();
    const SliceFit f = slice_fit(v.dims, v.spacing, rv.axis, static_cast<std::uint32_t>(std::max(r.width - 2, 1)), static_cast<std::uint32_t>(std::max(r.height - 2, 1)));
    const auto at = voxel_at(f, x - (r.x + 1), y - (r.y + 1));
    if (!at) return false;
    paint(rv, static_cast<std::size_t>(std::max(state_.slice[rv.axis], 0)), (*at)[0], (*at)[1]);
    slices_dirty_ = true;
    return true;
}

Pixels App::tf_canvas() {
    const Rect& r = state_.tf_canvas;
    CanvasHistogram h;
    if (scene_->has_volume()) {
        h.log_counts = scene_->log_igm();
        h.ni = Scene::kIgmBins[0];
        h.ng = Scene::kIgmBins[1];
        // Canvas x is the TF's intensity domain; the histogram spans the volume's range.
        const ValueRange range = scene_->render_data().range;
        if (const auto& d = scene_->tf().intensity_domain; d && range.max > range.min) {
            h.scale = ((*d)[1] - (*d)[0]) / (range.max - range.min);
            h.offset = ((*d)[0] - range.min) / (range.max - range.min);
        }
    }
    return canvas_image(state_.editor, scene_->tf(), h, static_cast<std::uint32_t>(r.width), static_cast<std::uint32_t>(r.height));
}

void App::render_views(const Layout& l, const char*& drawn, int& divisor_used) {
    if (scene_->has_volume() && l.view.width > 0 && l.view.height > 0) {
        scene_->settings.shading = state_.shading;
        scene_->settings.step = state_.step;
        scene_->settings.exposure = state_.auto_exposure ? 0 : state_.exposure;
        const bool moving = progressive_ && seconds_since(last_motion_) < kSettleSeconds;
        if (view_dirty_ || (coarse_shown_ && !moving)) {
            const auto t = Clock::now();
            const int divisor = moving ? coarse_divisor_ : 1;
            try {
                view_pixels_ = scene_->render(state_.camera, static_cast<std::uint32_t>(l.view.width), static_cast<std::uint32_t>(l.view.height), divisor);
            } catch (const std::exception& e) {
                set_status(std::string("render: ") + e.what(), true);
                view_pixels_ = {};
            }
            const double ms = 1000 * seconds_since(t);
            render_ms_last_ = ms;
            if (moving) {  // keep coarse frames near 30 per second
                if (ms > 33 && coarse_divisor_ < 8) ++coarse_divisor_;
                else if (ms < 10 && coarse_divisor_ > 2) --coarse_divisor_;
            } else {
                render_ms_ = ms;
            }
            coarse_shown_ = moving;
            view_dirty_ = false;
            drawn = moving ? "coarse" : "full";
            divisor_used = divisor;
        }
    } else {
        view_pixels_ = {};
        view_dirty_ = coarse_shown_ = false;
    }
    if (slices_dirty_ && l.show_slices) {
        const SliceAxis axes[] = {SliceAxis::axial, SliceAxis::coronal, SliceAxis::sagittal};
        for (int i = 0; i < 3; ++i) {
            const int axis = static_cast<int>(axes[i]);
            const auto k = static_cast<std::size_t>(std::max(state_.slice[axis], 0));
            const auto sw = static_cast<std::uint32_t>(std::max(l.slices[i].width - 2, 1)), sh = static_cast<std::uint32_t>(std::max(l.slices[i].height - 2, 1));
            slice_pixels_[i] = scene_->slice(axes[i], k, state_.window, state_.level, sw, sh);
            if (axis == state_.rules.axis && !state_.rules.slices.empty())
                tint_painted(slice_pixels_[i], slice_fit(scene_->volume().dims, scene_->volume().spacing, axis, sw, sh), state_.rules, k);
        }
    }
    slices_dirty_ = false;

}

void App::present(const Layout& l) {
    if (presenter_->begin_frame()) {
        const AttentionView& av = state_.attention;
        if (av.show && av.result && av.overlay.width > 0 && l.view.width > 0 && l.view.height > 0) {
            if (attention_fitted_.width != static_cast<std::uint32_t>(l.view.width) || attention_fitted_.height != static_cast<std::uint32_t>(l.view.height))
                attention_fitted_ = fit_into(av.overlay, static_cast<std::uint32_t>(l.view.width), static_cast<std::uint32_t>(l.view.height));
            presenter_->blit(attention_fitted_, l.view.x, l.view.y);
        } else {
            presenter_->blit(view_pixels_, l.view.x, l.view.y);
        }
        if (l.show_slices)
            for (int i = 0; i < 3; ++i) presenter_->blit(slice_pixels_[i], l.slices[i].x + 1, l.slices[i].y + 1);
        // The panels' pictures, drawn inside the UI where the panels placed them (ImGui's clip
        // rectangle crops them), each at the size it is shown at.
        const Pixels none;
        const Rect& hr = state_.histogram_image;
        if (histogram_ && hr.width > 0 &&
            (histogram_scaled_.width != static_cast<std::uint32_t>(hr.width) || histogram_scaled_.height != static_cast<std::uint32_t>(hr.height)))
            histogram_scaled_ = resize_nearest(*histogram_, static_cast<std::uint32_t>(hr.width), static_cast<std::uint32_t>(hr.height));  // once per size
        presenter_->picture(PictureSlot::histogram, histogram_ && hr.width > 0 ? histogram_scaled_ : none, hr);
        const Rect& cr = state_.comparison_image;
        presenter_->picture(PictureSlot::comparison,
                            comparison_ && cr.width > 0 ? resize_nearest(comparison_sheet_, static_cast<std::uint32_t>(cr.width), static_cast<std::uint32_t>(cr.height)) : none, cr);
        const Rect& sr = state_.som_image;
        if (sr.width > 0 && state_.clusters.session) {
            // Drawn near the size it is shown at, so that the cluster ids on it stay legible.
            const int scale = std::max(1, sr.width / std::max(1, state_.clusters.session->som.size));
            presenter_->picture(PictureSlot::som, resize_nearest(som_picture(state_.clusters, scale, true), static_cast<std::uint32_t>(sr.width), static_cast<std::uint32_t>(sr.height)), sr);
        } else {
            presenter_->picture(PictureSlot::som, none, sr);
        }
        presenter_->picture(PictureSlot::tf_canvas, state_.tf_canvas.width > 0 && state_.tf_canvas.height > 0 ? tf_canvas() : none, state_.tf_canvas);
        const bool shoot = pending_screenshot_ && !waiting_for_;
        Pixels shot;
        presenter_->end_frame(ImGui::GetDrawData(), shoot ? &shot : nullptr);
        if (shoot) {
            try {
                write_png(*pending_screenshot_, shot.width, shot.height, shot.rgba);
                std::fprintf(stderr, "vistf-viewer: wrote %s (%ux%u)\n", pending_screenshot_->c_str(), shot.width, shot.height);
            } catch (const std::exception& e) {
                ++failures_;
                std::fprintf(stderr, "vistf-viewer: %s\n", e.what());
            }
            pending_screenshot_.reset();
        }
    } else if (pending_screenshot_ && !waiting_for_) {
        ++failures_;
        std::fprintf(stderr, "vistf-viewer: cannot take a screenshot of a minimised window\n");
        pending_screenshot_.reset();
    }
}

}  // namespace vistf::viewer
