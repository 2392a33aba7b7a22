#pragma once
// The presenter's Vulkan state, shared by presenter_setup.cpp (instance, device, swapchain) and
// presenter.cpp (the frames). Internal to the viewer.
#include <algorithm>
#include <cstdio>
#include <cstring>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include <vulkan/vulkan_raii.hpp>
#define GLFW_INCLUDE_VULKAN  // glfwCreateWindowSurface
#include <GLFW/glfw3.h>
#include <imgui.h>
#include <imgui_impl_vulkan.h>

#include "engine/util/errors.hpp"
#include "engine/util/text.hpp"
#include "ui/viewer/presenter.hpp"

namespace vistf::viewer {

struct MessageLog {
    mutable std::mutex mutex;
    std::vector<std::string> list;
};

struct Blit {
    vk::DeviceSize offset;  // in the staging buffer
    vk::Offset3D at;
    vk::Extent3D extent;
    std::uint32_t row_length;  // of the source, in texels
};

// One host-visible buffer that grows as needed (staging and readback).
struct HostBuffer {
    vk::raii::Buffer buffer{nullptr};
    vk::raii::DeviceMemory memory{nullptr};
    void* mapped = nullptr;
    vk::DeviceSize size = 0;
};

struct Presenter::Impl {
    GLFWwindow* window;
    MessageLog log;
    vk::raii::Context loader;
    vk::raii::Instance instance{nullptr};
    vk::raii::DebugUtilsMessengerEXT messenger{nullptr};
    vk::raii::SurfaceKHR surface{nullptr};
    vk::raii::PhysicalDevice physical{nullptr};
    vk::raii::Device device{nullptr};
    vk::raii::Queue queue{nullptr};
    std::uint32_t family = 0;
    std::string device_name;
    vk::SurfaceFormatKHR format;
    vk::raii::RenderPass render_pass{nullptr};
    vk::raii::DescriptorPool imgui_pool{nullptr};
    vk::raii::CommandPool pool{nullptr};
    vk::raii::CommandBuffer cmd{nullptr};
    vk::raii::Fence frame_done{nullptr};
    // One acquire semaphore for the one frame in flight (the fence orders its reuse); one
    // present semaphore per swapchain image, since a present may still wait on image i's
    // semaphore when the next frame is submitted (the swapchain semaphore-reuse hazard).
    vk::raii::Semaphore image_ready{nullptr};
    std::vector<vk::raii::Semaphore> render_done;
    // The swapchain and what depends on it.
    vk::raii::SwapchainKHR swapchain{nullptr};
    std::vector<vk::Image> images;
    std::vector<vk::raii::ImageView> views;
    std::vector<vk::raii::Framebuffer> framebuffers;
    vk::Extent2D extent{0, 0};
    std::uint32_t min_images = 2;
    bool stale = true;  // recreate before the next acquire
    int generation = 0;
    bool imgui_ready = false;
    std::unique_ptr<PictureLayer> pictures;  // needs the render pass; before ImGui's backend goes
    // This frame.
    std::uint32_t image_index = 0;
    bool in_frame = false;
    std::vector<Blit> blits;
    std::vector<std::uint8_t> staged;  // the blits' pixels, in the swapchain's byte order
    HostBuffer staging, readback;

    Impl(GLFWwindow* w, bool validation, const std::string& preferred);
    ~Impl();
    void pick_device(const std::string& preferred);
    void create_swapchain();
    void ensure(HostBuffer& b, vk::DeviceSize bytes, vk::BufferUsageFlags usage);
    void record(ImDrawData* draw, bool screenshot);
    bool bgra() const { return format.format == vk::Format::eB8G8R8A8Unorm; }
};

}  // namespace vistf::viewer
