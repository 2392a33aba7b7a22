#pragma once
// The panels' pictures (the TF canvas, the IGM histogram, the SOM, the comparison sheet) as
// textures drawn inside Dear ImGui's frame, in its draw order, so that what ImGui draws after
// them (a combo's popup, a tooltip) covers them. Debian's ImGui 1.86 Vulkan backend binds one
// texture (the font) and cannot change it per draw, so a panel adds a draw callback where its
// picture goes (picture_callback) and the callback draws the picture's quad with a pipeline of
// its own; ImDrawCallback_ResetRenderState then gives ImGui its state back. Vulkan stays in
// the presenter's files: panels see only the callback and the slot.
#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include <vulkan/vulkan_raii.hpp>

#include "ui/viewer/pixels.hpp"
#include "ui/viewer/viewer_state.hpp"

struct ImDrawList;
struct ImDrawCmd;

namespace vistf::viewer {

enum class PictureSlot : std::size_t { tf_canvas, histogram, som, comparison, count };

/// What a panel needs to place a picture: the draw callback and the user data of each slot.
struct PictureHooks {
    void (*draw)(const ImDrawList*, const ImDrawCmd*) = nullptr;
    std::array<void*, static_cast<std::size_t>(PictureSlot::count)> slots{};
    void* of(PictureSlot s) const { return slots[static_cast<std::size_t>(s)]; }
};

/// Adds `slot`'s picture to the current ImGui window's draw list at this point (the panel has
/// reserved its rectangle), then gives ImGui its render state back. Nothing without hooks.
void picture_callback(const PictureHooks& hooks, PictureSlot slot);

class PictureLayer {
public:
    PictureLayer(const vk::raii::Device& device, const vk::raii::PhysicalDevice& physical, vk::RenderPass render_pass);

    PictureHooks hooks();
    /// This frame's picture in `slot`, placed at `rect` (window pixels); an empty one is not drawn.
    void set(PictureSlot slot, const Pixels& pixels, const Rect& rect);
    /// Outside a render pass: uploads the pictures set since the last frame.
    void record_uploads(const vk::raii::CommandBuffer& cmd);
    /// Before ImGui's draw data is recorded: where the callbacks draw, and the frame's size.
    void begin_ui(vk::CommandBuffer cmd, vk::Extent2D framebuffer, float display_x, float display_y, float scale_x, float scale_y);

private:
    struct Slot {
        PictureLayer* layer = nullptr;
        vk::raii::Image image{nullptr};
        vk::raii::DeviceMemory memory{nullptr};
        vk::raii::ImageView view{nullptr};
        vk::raii::DescriptorSet set{nullptr};
        std::uint32_t width = 0, height = 0;
        Rect rect;
        bool shown = false, fresh = false;  // set this frame; its pixels not yet uploaded
        std::size_t staged_at = 0;          // in the staging buffer
        std::vector<std::uint8_t> rgba;     // this frame's pixels, opaque
    };
    static void draw(const ImDrawList*, const ImDrawCmd* cmd);
    void make_image(Slot& s, std::uint32_t width, std::uint32_t height);
    std::uint32_t memory_type(std::uint32_t bits, vk::MemoryPropertyFlags want) const;

    const vk::raii::Device& device_;
    const vk::raii::PhysicalDevice& physical_;
    vk::raii::Sampler sampler_{nullptr};
    vk::raii::DescriptorSetLayout set_layout_{nullptr};
    vk::raii::PipelineLayout pipeline_layout_{nullptr};
    vk::raii::Pipeline pipeline_{nullptr};
    vk::raii::DescriptorPool pool_{nullptr};
    vk::raii::Buffer staging_{nullptr};
    vk::raii::DeviceMemory staging_memory_{nullptr};
    void* staging_mapped_ = nullptr;
    std::size_t staging_size_ = 0;
    std::array<Slot, static_cast<std::size_t>(PictureSlot::count)> slots_;
    // The frame being recorded, for the callbacks.
    vk::CommandBuffer cmd_{};
    vk::Extent2D extent_{};
    float display_x_ = 0, display_y_ = 0, scale_x_ = 1, scale_y_ = 1;
};

}  // namespace vistf::viewer
