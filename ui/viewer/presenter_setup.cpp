// Setting up the window's Vulkan side: instance (with validation when asked), the device that
// presents, the swapchain and its recreation, and Dear ImGui's backend.
#include "ui/viewer/presenter_impl.hpp"

namespace vistf::viewer {

namespace {

constexpr const char* kValidationLayer = "VK_LAYER_KHRONOS_validation";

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

}  // namespace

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
    pictures = std::make_unique<PictureLayer>(device, physical, *render_pass);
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
    // One per image, grown as needed. Reusing them for the new swapchain's images is safe
    // because of the device.waitIdle() above: no present still waits on any of them.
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

}  // namespace vistf::viewer
