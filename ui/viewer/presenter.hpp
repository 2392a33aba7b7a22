#pragma once
// The viewer's window on the screen: a Vulkan instance with the window-system extensions, the
// swapchain of a GLFW window, and Dear ImGui's Vulkan backend drawing into it. It is the only
// viewer code that calls Vulkan; panels and the app see frames, rectangles and RGBA8 pixels.
//
// The engine renders on its own gpu::Context (the same device by name where it can present);
// its images reach the frame as host pixels: the 3-D and slice views copied into the swapchain
// image under the UI, the panels' pictures as textures drawn inside the UI (picture_layer.hpp).
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "ui/viewer/picture_layer.hpp"
#include "ui/viewer/pixels.hpp"

struct GLFWwindow;
struct ImDrawData;

namespace vistf::viewer {

class Presenter {
public:
    /// Creates the swapchain for `window` and initialises ImGui's Vulkan backend (ImGui's
    /// context and its GLFW backend must exist). `preferred_device`: a substring of the device
    /// name to present on (the engine's), empty for any that can present.
    Presenter(GLFWwindow* window, bool validation, const std::string& preferred_device);
    ~Presenter();
    Presenter(const Presenter&) = delete;
    Presenter& operator=(const Presenter&) = delete;

    /// Starts a frame: waits for the previous one and acquires an image, recreating the
    /// swapchain when the window was resized or it went out of date. False while the window
    /// has no area (minimised): draw nothing then.
    bool begin_frame();
    /// Queues `pixels` to be copied to (x, y) of this frame, clipped to it, under the UI.
    void blit(const Pixels& pixels, int x, int y);
    /// The panels' picture callbacks (valid while the presenter lives).
    PictureHooks picture_hooks();
    /// This frame's picture in `slot`, where its panel placed it (window pixels).
    void picture(PictureSlot slot, const Pixels& pixels, const Rect& rect);
    /// Records the UI over the views, submits and presents. With `screenshot`, the whole frame
    /// as it was presented is read back into it.
    void end_frame(ImDrawData* draw_data, Pixels* screenshot = nullptr);

    std::uint32_t width() const;
    std::uint32_t height() const;
    const std::string& device_name() const;
    /// Validation messages of the presentation instance (with validation on).
    std::vector<std::string> validation_messages() const;
    /// Times the swapchain was (re)created, for tests of resizing.
    int swapchain_generation() const;
    /// Images of the swapchain now, and the present semaphores kept (at least one per image).
    std::size_t swapchain_images() const;
    std::size_t present_semaphores() const;

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace vistf::viewer
