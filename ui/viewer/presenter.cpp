#include "ui/viewer/presenter.hpp"

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <mutex>

#include <vulkan/vulkan_raii.hpp>
#define GLFW_INCLUDE_VULKAN  // glfwCreateWindowSurface
#include <GLFW/glfw3.h>
#include <imgui.h>
#include <imgui_impl_vulkan.h>

#include "engine/util/errors.hpp"
#include "engine/util/text.hpp"

namespace vistf::viewer {

namespace {

constexpr const char* kValidationLayer = "VK_LAYER_KHRONOS_validation";

struct MessageLog {
    mutable std::mutex mutex;
    std::vector<std::string> list;
};

VKAPI_ATTR VkBool32 VKAPI_CALL on_message(VkDebugUtilsMessageSeverityFlagBitsEXT severity, VkDebugUtilsMessageTypeFlagsEXT,
                                          const VkDebugUtilsMessengerCallbackDataEXT* data, void* user) {
    auto* log = static_cast<MessageLog*>(user);
    const std::string msg = std::string(severity >= VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT ? "error: " : "warning: ") +
                            (data && data->pMessage ? data->pMessage : "(no message)");
    std::fprintf(stderr, "vulkan validation (viewer) %s\n", msg.c_str());
    std::lock_guard lock(log->mutex);
    log->list.push_back(msg);
    return VK_FALSE;
}

void check_imgui(VkResult r) {
    if (r != VK_SUCCESS) throw DeviceError("Dear ImGui's Vulkan backend: VkResult " + std::to_string(static_cast<int>(r)));
}

struct Blit {
    vk::DeviceSize offset;  // in the staging buffer
    vk::Offset3D at;
    vk::Extent3D extent;
    std::uint32_t row_length;  // of the source, in texels
    Layer layer;
};

// One host-visible buffer that grows as needed (staging and readback).
struct HostBuffer {
    vk::raii::Buffer buffer{nullptr};
    vk::raii::DeviceMemory memory{nullptr};
    void* mapped = nullptr;
    vk::DeviceSize size = 0;
};

}  // namespace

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

Presenter::Impl::Impl(GLFWwindow* w, bool validation, const std::string& preferred) : window(w) {
    std::uint32_t count = 0;
    const char** glfw_ext = glfwGetRequiredInstanceExtensions(&count);
    if (!glfw_ext) throw DeviceError("GLFW finds no Vulkan window-system support (is a Vulkan driver installed, and a display?)");
    std::vector<const char*> extensions(glfw_ext, glfw_ext + count), layers;
    if (validation) {
        const auto available = loader.enumerateInstanceLayerProperties();
        if (std::none_of(available.begin(), available.end(), [](const auto& l) { return std::string(l.layerName.data()) == kValidationLayer; }))
            throw DeviceError(std::string("validation was requested but ") + kValidationLayer + " is not installed (apt-get install vulkan-validationlayers)");
        layers.push_back(kValidationLayer);
        extensions.push_back(VK_EXT_DEBUG_UTILS_EXTENSION_NAME);
    }
    vk::ApplicationInfo app{.pApplicationName = "vistf-viewer", .applicationVersion = 1, .pEngineName = "vistf", .engineVersion = 1,
                            .apiVersion = VK_API_VERSION_1_2};
    instance = vk::raii::Instance(loader, vk::InstanceCreateInfo{.pApplicationInfo = &app,
                                                                 .enabledLayerCount = static_cast<std::uint32_t>(layers.size()),
                                                                 .ppEnabledLayerNames = layers.data(),
                                                                 .enabledExtensionCount = static_cast<std::uint32_t>(extensions.size()),
                                                                 .ppEnabledExtensionNames = extensions.data()});
    if (validation)
        messenger = vk::raii::DebugUtilsMessengerEXT(
            instance, vk::DebugUtilsMessengerCreateInfoEXT{
                          .messageSeverity = vk::DebugUtilsMessageSeverityFlagBitsEXT::eWarning | vk::DebugUtilsMessageSeverityFlagBitsEXT::eError,
                          .messageType = vk::DebugUtilsMessageTypeFlagBitsEXT::eGeneral | vk::DebugUtilsMessageTypeFlagBitsEXT::eValidation,
                          .pfnUserCallback = &on_message,
                          .pUserData = &log});
    VkSurfaceKHR raw = VK_NULL_HANDLE;
    if (glfwCreateWindowSurface(static_cast<VkInstance>(*instance), window, nullptr, &raw) != VK_SUCCESS)
        throw DeviceError("cannot create a Vulkan surface for the window");
    surface = vk::raii::SurfaceKHR(instance, raw);
    pick_device(preferred);

    const float priority = 1;
    vk::DeviceQueueCreateInfo qi{.queueFamilyIndex = family, .queueCount = 1, .pQueuePriorities = &priority};
    const char* dev_ext[] = {VK_KHR_SWAPCHAIN_EXTENSION_NAME};
    device = vk::raii::Device(physical, vk::DeviceCreateInfo{.queueCreateInfoCount = 1, .pQueueCreateInfos = &qi, .enabledExtensionCount = 1,
                                                             .ppEnabledExtensionNames = dev_ext});
    queue = device.getQueue(family, 0);

    // UNORM, so ImGui's colours and the engine's 8-bit pixels reach the screen unchanged.
    const auto formats = physical.getSurfaceFormatsKHR(*surface);
    format = formats.front();
    for (const auto& f : formats)
        if ((f.format == vk::Format::eB8G8R8A8Unorm || f.format == vk::Format::eR8G8B8A8Unorm) && f.colorSpace == vk::ColorSpaceKHR::eSrgbNonlinear) {
            format = f;
            break;
        }
    if (format.format != vk::Format::eB8G8R8A8Unorm && format.format != vk::Format::eR8G8B8A8Unorm)
        throw DeviceError("the window offers no 8-bit RGBA or BGRA UNORM format (" + vk::to_string(format.format) + ")");

    // The views are copied in before the pass, so it loads the image and keeps its layout;
    // barriers outside the pass move it to and from the transfer and present layouts.
    vk::AttachmentDescription colour{.format = format.format,
                                     .samples = vk::SampleCountFlagBits::e1,
                                     .loadOp = vk::AttachmentLoadOp::eLoad,
                                     .storeOp = vk::AttachmentStoreOp::eStore,
                                     .stencilLoadOp = vk::AttachmentLoadOp::eDontCare,
                                     .stencilStoreOp = vk::AttachmentStoreOp::eDontCare,
                                     .initialLayout = vk::ImageLayout::eColorAttachmentOptimal,
                                     .finalLayout = vk::ImageLayout::eColorAttachmentOptimal};
    vk::AttachmentReference ref{.attachment = 0, .layout = vk::ImageLayout::eColorAttachmentOptimal};
    vk::SubpassDescription subpass{.pipelineBindPoint = vk::PipelineBindPoint::eGraphics, .colorAttachmentCount = 1, .pColorAttachments = &ref};
    render_pass = vk::raii::RenderPass(device, vk::RenderPassCreateInfo{.attachmentCount = 1, .pAttachments = &colour, .subpassCount = 1, .pSubpasses = &subpass});

    vk::DescriptorPoolSize sizes{.type = vk::DescriptorType::eCombinedImageSampler, .descriptorCount = 8};
    imgui_pool = vk::raii::DescriptorPool(device, vk::DescriptorPoolCreateInfo{.flags = vk::DescriptorPoolCreateFlagBits::eFreeDescriptorSet,
                                                                               .maxSets = 8, .poolSizeCount = 1, .pPoolSizes = &sizes});
    pool = vk::raii::CommandPool(device, vk::CommandPoolCreateInfo{.flags = vk::CommandPoolCreateFlagBits::eResetCommandBuffer, .queueFamilyIndex = family});
    cmd = std::move(vk::raii::CommandBuffers(device, vk::CommandBufferAllocateInfo{.commandPool = *pool, .level = vk::CommandBufferLevel::ePrimary,
                                                                                   .commandBufferCount = 1})
                        .front());
    frame_done = vk::raii::Fence(device, vk::FenceCreateInfo{.flags = vk::FenceCreateFlagBits::eSignaled});
    image_ready = vk::raii::Semaphore(device, vk::SemaphoreCreateInfo{});
    create_swapchain();

    ImGui_ImplVulkan_InitInfo info{};
    info.Instance = static_cast<VkInstance>(*instance);
    info.PhysicalDevice = static_cast<VkPhysicalDevice>(*physical);
    info.Device = static_cast<VkDevice>(*device);
    info.QueueFamily = family;
    info.Queue = static_cast<VkQueue>(*queue);
    info.DescriptorPool = static_cast<VkDescriptorPool>(*imgui_pool);
    info.MinImageCount = min_images;
    info.ImageCount = static_cast<std::uint32_t>(images.size());
    info.MSAASamples = VK_SAMPLE_COUNT_1_BIT;
    info.CheckVkResultFn = &check_imgui;
    if (!ImGui_ImplVulkan_Init(&info, static_cast<VkRenderPass>(*render_pass))) throw DeviceError("Dear ImGui's Vulkan backend failed to start");
    imgui_ready = true;
    // The font atlas, uploaded once.
    cmd.begin(vk::CommandBufferBeginInfo{.flags = vk::CommandBufferUsageFlagBits::eOneTimeSubmit});
    ImGui_ImplVulkan_CreateFontsTexture(static_cast<VkCommandBuffer>(*cmd));
    cmd.end();
    device.resetFences(*frame_done);
    const vk::CommandBuffer c = *cmd;
    queue.submit(vk::SubmitInfo{.commandBufferCount = 1, .pCommandBuffers = &c}, *frame_done);
    (void)device.waitForFences(*frame_done, true, UINT64_MAX);
    ImGui_ImplVulkan_DestroyFontUploadObjects();
}

Presenter::Impl::~Impl() {
    if (*device) device.waitIdle();
    if (imgui_ready) ImGui_ImplVulkan_Shutdown();
}

void Presenter::Impl::pick_device(const std::string& preferred) {
    vk::raii::PhysicalDevices devices(instance);
    int best = -1, best_score = -1;
    std::string why;
    for (std::size_t i = 0; i < devices.size(); ++i) {
        const auto props = devices[i].getProperties();
        const auto families = devices[i].getQueueFamilyProperties();
        for (std::uint32_t f = 0; f < families.size(); ++f) {
            if (!(families[f].queueFlags & vk::QueueFlagBits::eGraphics) || !devices[i].getSurfaceSupportKHR(f, *surface)) continue;
            // The engine's device first, so both run on one GPU; then discrete over the rest.
            int score = props.deviceType == vk::PhysicalDeviceType::eDiscreteGpu ? 2 : props.deviceType == vk::PhysicalDeviceType::eCpu ? 0 : 1;
            if (!preferred.empty() && text::lower(props.deviceName.data()).find(text::lower(preferred)) != std::string::npos) score += 10;
            if (score > best_score) {
                best_score = score;
                best = static_cast<int>(i);
                family = f;
            }
            break;
        }
        why += std::string("\n  ") + props.deviceName.data();
    }
    if (best < 0) throw DeviceError("no Vulkan device can present to this window:" + (why.empty() ? std::string(" the loader found none") : why));
    physical = std::move(devices[static_cast<std::size_t>(best)]);
    device_name = physical.getProperties().deviceName.data();
}

void Presenter::Impl::create_swapchain() {
    int w = 0, h = 0;
    glfwGetFramebufferSize(window, &w, &h);
    const auto caps = physical.getSurfaceCapabilitiesKHR(*surface);
    extent = caps.currentExtent.width != UINT32_MAX
                 ? caps.currentExtent
                 : vk::Extent2D{std::clamp<std::uint32_t>(static_cast<std::uint32_t>(std::max(w, 0)), caps.minImageExtent.width, caps.maxImageExtent.width),
                                std::clamp<std::uint32_t>(static_cast<std::uint32_t>(std::max(h, 0)), caps.minImageExtent.height, caps.maxImageExtent.height)};
    if (extent.width == 0 || extent.height == 0) return;  // minimised: try again later
    const vk::ImageUsageFlags usage = vk::ImageUsageFlagBits::eColorAttachment | vk::ImageUsageFlagBits::eTransferDst | vk::ImageUsageFlagBits::eTransferSrc;
    if ((caps.supportedUsageFlags & usage) != usage) throw DeviceError("the window's swapchain cannot be a transfer source and destination");
    min_images = std::max(2u, caps.minImageCount);
    std::uint32_t want = caps.minImageCount + 1;
    if (caps.maxImageCount) want = std::min(want, caps.maxImageCount);
    device.waitIdle();
    framebuffers.clear();
    views.clear();
    vk::SwapchainCreateInfoKHR info{.surface = *surface,
                                    .minImageCount = want,
                                    .imageFormat = format.format,
                                    .imageColorSpace = format.colorSpace,
                                    .imageExtent = extent,
                                    .imageArrayLayers = 1,
                                    .imageUsage = usage,
                                    .imageSharingMode = vk::SharingMode::eExclusive,
                                    .preTransform = caps.currentTransform,
                                    .compositeAlpha = vk::CompositeAlphaFlagBitsKHR::eOpaque,
                                    .presentMode = vk::PresentModeKHR::eFifo,  // always supported
                                    .clipped = VK_TRUE,
                                    .oldSwapchain = *swapchain};
    vk::raii::SwapchainKHR next(device, info);
    swapchain = std::move(next);
    images = swapchain.getImages();
    for (const vk::Image image : images) {
        views.emplace_back(device, vk::ImageViewCreateInfo{.image = image,
                                                           .viewType = vk::ImageViewType::e2D,
                                                           .format = format.format,
                                                           .subresourceRange = {vk::ImageAspectFlagBits::eColor, 0, 1, 0, 1}});
        const vk::ImageView v = *views.back();
        framebuffers.emplace_back(device, vk::FramebufferCreateInfo{.renderPass = *render_pass, .attachmentCount = 1, .pAttachments = &v,
                                                                    .width = extent.width, .height = extent.height, .layers = 1});
    }
    // Grown, never replaced: a present of the old swapchain may still wait on one of them.
    while (render_done.size() < images.size()) render_done.emplace_back(device, vk::SemaphoreCreateInfo{});
    if (imgui_ready) ImGui_ImplVulkan_SetMinImageCount(min_images);
    stale = false;
    ++generation;
}

void Presenter::Impl::ensure(HostBuffer& b, vk::DeviceSize bytes, vk::BufferUsageFlags usage) {
    if (b.size >= bytes) return;
    b = HostBuffer{};
    bytes = std::max<vk::DeviceSize>(bytes, 1 << 20);
    b.buffer = vk::raii::Buffer(device, vk::BufferCreateInfo{.size = bytes, .usage = usage, .sharingMode = vk::SharingMode::eExclusive});
    const auto req = b.buffer.getMemoryRequirements();
    const auto props = physical.getMemoryProperties();
    const auto want = vk::MemoryPropertyFlagBits::eHostVisible | vk::MemoryPropertyFlagBits::eHostCoherent;
    std::uint32_t type = UINT32_MAX;
    for (std::uint32_t i = 0; i < props.memoryTypeCount; ++i)
        if ((req.memoryTypeBits & (1u << i)) && (props.memoryTypes[i].propertyFlags & want) == want) {
            type = i;
            break;
        }
    if (type == UINT32_MAX) throw DeviceError("no host-visible coherent memory for the viewer's staging buffer");
    b.memory = vk::raii::DeviceMemory(device, vk::MemoryAllocateInfo{.allocationSize = req.size, .memoryTypeIndex = type});
    b.buffer.bindMemory(*b.memory, 0);
    b.mapped = b.memory.mapMemory(0, VK_WHOLE_SIZE);
    b.size = bytes;
}

void Presenter::Impl::record(ImDrawData* draw, bool screenshot) {
    const vk::Image image = images[image_index];
    const vk::ImageSubresourceRange all{vk::ImageAspectFlagBits::eColor, 0, 1, 0, 1};
    const auto barrier = [&](vk::ImageLayout from, vk::ImageLayout to, vk::PipelineStageFlags src_stage, vk::AccessFlags src,
                             vk::PipelineStageFlags dst_stage, vk::AccessFlags dst) {
        vk::ImageMemoryBarrier b{.srcAccessMask = src, .dstAccessMask = dst, .oldLayout = from, .newLayout = to,
                                 .srcQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED, .dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED,
                                 .image = image, .subresourceRange = all};
        cmd.pipelineBarrier(src_stage, dst_stage, {}, {}, {}, b);
    };
    const auto copy_layer = [&](Layer layer) {
        for (const Blit& b : blits)
            if (b.layer == layer)
                cmd.copyBufferToImage(*staging.buffer, image, vk::ImageLayout::eTransferDstOptimal,
                                      vk::BufferImageCopy{.bufferOffset = b.offset, .bufferRowLength = b.row_length, .bufferImageHeight = 0,
                                                          .imageSubresource = {vk::ImageAspectFlagBits::eColor, 0, 0, 1},
                                                          .imageOffset = b.at, .imageExtent = b.extent});
    };
    const bool over = std::any_of(blits.begin(), blits.end(), [](const Blit& b) { return b.layer == Layer::over; });
    using S = vk::PipelineStageFlagBits;
    using A = vk::AccessFlagBits;
    cmd.begin(vk::CommandBufferBeginInfo{.flags = vk::CommandBufferUsageFlagBits::eOneTimeSubmit});
    // The acquire semaphore is waited on at the transfer stage, where the image is first used.
    barrier(vk::ImageLayout::eUndefined, vk::ImageLayout::eTransferDstOptimal, S::eTransfer, {}, S::eTransfer, A::eTransferWrite);
    cmd.clearColorImage(image, vk::ImageLayout::eTransferDstOptimal, vk::ClearColorValue{std::array<float, 4>{0.06f, 0.06f, 0.07f, 1.0f}}, all);
    barrier(vk::ImageLayout::eTransferDstOptimal, vk::ImageLayout::eTransferDstOptimal, S::eTransfer, A::eTransferWrite, S::eTransfer, A::eTransferWrite);
    copy_layer(Layer::under);
    barrier(vk::ImageLayout::eTransferDstOptimal, vk::ImageLayout::eColorAttachmentOptimal, S::eTransfer, A::eTransferWrite, S::eColorAttachmentOutput,
            A::eColorAttachmentRead | A::eColorAttachmentWrite);
    const vk::Framebuffer fb = *framebuffers[image_index];
    cmd.beginRenderPass(vk::RenderPassBeginInfo{.renderPass = *render_pass, .framebuffer = fb, .renderArea = {{0, 0}, extent}}, vk::SubpassContents::eInline);
    if (draw) ImGui_ImplVulkan_RenderDrawData(draw, static_cast<VkCommandBuffer>(*cmd));
    cmd.endRenderPass();
    vk::ImageLayout now = vk::ImageLayout::eColorAttachmentOptimal;
    vk::PipelineStageFlags last_stage = S::eColorAttachmentOutput;
    vk::AccessFlags last_access = A::eColorAttachmentWrite;
    if (over) {
        barrier(now, vk::ImageLayout::eTransferDstOptimal, last_stage, last_access, S::eTransfer, A::eTransferWrite);
        copy_layer(Layer::over);
        now = vk::ImageLayout::eTransferDstOptimal;
        last_stage = S::eTransfer;
        last_access = A::eTransferWrite;
    }
    if (screenshot) {
        barrier(now, vk::ImageLayout::eTransferSrcOptimal, last_stage, last_access, S::eTransfer, A::eTransferRead);
        cmd.copyImageToBuffer(image, vk::ImageLayout::eTransferSrcOptimal, *readback.buffer,
                              vk::BufferImageCopy{.bufferOffset = 0, .imageSubresource = {vk::ImageAspectFlagBits::eColor, 0, 0, 1},
                                                  .imageExtent = {extent.width, extent.height, 1}});
        // The host reads the buffer after the fence.
        vk::BufferMemoryBarrier to_host{.srcAccessMask = A::eTransferWrite, .dstAccessMask = A::eHostRead,
                                        .srcQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED, .dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED,
                                        .buffer = *readback.buffer, .offset = 0, .size = VK_WHOLE_SIZE};
        cmd.pipelineBarrier(S::eTransfer, S::eHost, {}, {}, to_host, {});
        now = vk::ImageLayout::eTransferSrcOptimal;
        last_stage = S::eTransfer;
        last_access = {};
    }
    barrier(now, vk::ImageLayout::ePresentSrcKHR, last_stage, last_access, S::eBottomOfPipe, {});
    cmd.end();
}

Presenter::Presenter(GLFWwindow* window, bool validation, const std::string& preferred_device)
    : impl_(std::make_unique<Impl>(window, validation, preferred_device)) {}

Presenter::~Presenter() = default;

bool Presenter::begin_frame() {
    Impl& m = *impl_;
    m.blits.clear();
    m.staged.clear();
    m.in_frame = false;
    (void)m.device.waitForFences(*m.frame_done, true, UINT64_MAX);
    int w = 0, h = 0;
    glfwGetFramebufferSize(m.window, &w, &h);
    if (w <= 0 || h <= 0) return false;
    if (m.stale || static_cast<std::uint32_t>(w) != m.extent.width || static_cast<std::uint32_t>(h) != m.extent.height) m.create_swapchain();
    if (m.extent.width == 0 || m.extent.height == 0) return false;
    for (int attempt = 0; attempt < 2; ++attempt) {
        vk::Result r;
        try {
            std::tie(r, m.image_index) = m.swapchain.acquireNextImage(UINT64_MAX, *m.image_ready);
        } catch (const vk::OutOfDateKHRError&) {
            r = vk::Result::eErrorOutOfDateKHR;
        }
        if (r == vk::Result::eSuccess || r == vk::Result::eSuboptimalKHR) {
            m.stale = r == vk::Result::eSuboptimalKHR;
            m.in_frame = true;
            return true;
        }
        m.create_swapchain();
        if (m.extent.width == 0 || m.extent.height == 0) return false;
    }
    return false;
}

void Presenter::blit(const Pixels& p, int x, int y, Layer layer) {
    Impl& m = *impl_;
    if (!m.in_frame || p.width == 0 || p.height == 0) return;
    const int x0 = std::max(x, 0), y0 = std::max(y, 0);
    const int x1 = std::min<int>(x + static_cast<int>(p.width), static_cast<int>(m.extent.width));
    const int y1 = std::min<int>(y + static_cast<int>(p.height), static_cast<int>(m.extent.height));
    if (x1 <= x0 || y1 <= y0) return;
    const auto w = static_cast<std::uint32_t>(x1 - x0), h = static_cast<std::uint32_t>(y1 - y0);
    const std::size_t offset = m.staged.size();  // a multiple of 4, as copies need
    m.staged.resize(offset + std::size_t{w} * h * 4);
    for (std::uint32_t row = 0; row < h; ++row) {
        const std::uint8_t* src = p.rgba.data() + ((std::size_t(row) + (y0 - y)) * p.width + (x0 - x)) * 4;
        std::uint8_t* dst = m.staged.data() + offset + std::size_t(row) * w * 4;
        for (std::uint32_t i = 0; i < w; ++i) {
            const std::uint8_t* s = src + i * 4;
            std::uint8_t* d = dst + i * 4;
            d[0] = m.bgra() ? s[2] : s[0];
            d[1] = s[1];
            d[2] = m.bgra() ? s[0] : s[2];
            d[3] = 255;
        }
    }
    m.blits.push_back({offset, {x0, y0, 0}, {w, h, 1}, w, layer});
}

void Presenter::end_frame(ImDrawData* draw_data, Pixels* screenshot) {
    Impl& m = *impl_;
    if (!m.in_frame) return;
    m.in_frame = false;
    m.ensure(m.staging, std::max<std::size_t>(m.staged.size(), 4), vk::BufferUsageFlagBits::eTransferSrc);
    if (!m.staged.empty()) std::memcpy(m.staging.mapped, m.staged.data(), m.staged.size());
    const vk::DeviceSize shot_bytes = vk::DeviceSize{m.extent.width} * m.extent.height * 4;
    if (screenshot) m.ensure(m.readback, shot_bytes, vk::BufferUsageFlagBits::eTransferDst);
    m.cmd.reset();
    m.record(draw_data, screenshot != nullptr);
    m.device.resetFences(*m.frame_done);
    const vk::PipelineStageFlags wait_stage = vk::PipelineStageFlagBits::eTransfer;
    const vk::CommandBuffer c = *m.cmd;
    const vk::Semaphore wait = *m.image_ready, signal = *m.render_done[m.image_index];
    m.queue.submit(vk::SubmitInfo{.waitSemaphoreCount = 1, .pWaitSemaphores = &wait, .pWaitDstStageMask = &wait_stage, .commandBufferCount = 1,
                                  .pCommandBuffers = &c, .signalSemaphoreCount = 1, .pSignalSemaphores = &signal},
                   *m.frame_done);
    const vk::SwapchainKHR sc = *m.swapchain;
    try {
        const vk::Result r = m.queue.presentKHR(vk::PresentInfoKHR{.waitSemaphoreCount = 1, .pWaitSemaphores = &signal, .swapchainCount = 1,
                                                                   .pSwapchains = &sc, .pImageIndices = &m.image_index});
        if (r == vk::Result::eSuboptimalKHR) m.stale = true;
    } catch (const vk::OutOfDateKHRError&) {
        m.stale = true;
    }
    if (screenshot) {
        (void)m.device.waitForFences(*m.frame_done, true, UINT64_MAX);
        screenshot->width = m.extent.width;
        screenshot->height = m.extent.height;
        screenshot->rgba.resize(shot_bytes);
        const auto* src = static_cast<const std::uint8_t*>(m.readback.mapped);
        for (std::size_t i = 0; i < shot_bytes; i += 4) {
            screenshot->rgba[i] = m.bgra() ? src[i + 2] : src[i];
            screenshot->rgba[i + 1] = src[i + 1];
            screenshot->rgba[i + 2] = m.bgra() ? src[i] : src[i + 2];
            screenshot->rgba[i + 3] = 255;
        }
    }
}

std::uint32_t Presenter::width() const { return impl_->extent.width; }
std::uint32_t Presenter::height() const { return impl_->extent.height; }
const std::string& Presenter::device_name() const { return impl_->device_name; }
int Presenter::swapchain_generation() const { return impl_->generation; }
std::size_t Presenter::swapchain_images() const { return impl_->images.size(); }
std::size_t Presenter::present_semaphores() const { return impl_->render_done.size(); }

std::vector<std::string> Presenter::validation_messages() const {
    std::lock_guard lock(impl_->log.mutex);
    return impl_->log.list;
}

}  // namespace vistf::viewer
