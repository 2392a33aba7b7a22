#include "ui/viewer/picture_layer.hpp"

#include <algorithm>
#include <cstring>
#include <vector>

#include <imgui.h>
#include <shaders/spirv.hpp>

#include "engine/util/errors.hpp"

namespace vistf::viewer {

void picture_callback(const PictureHooks& hooks, PictureSlot slot) {
    if (!hooks.draw) return;
    ImDrawList* list = ImGui::GetWindowDrawList();
    list->AddCallback(hooks.draw, hooks.of(slot));
    list->AddCallback(ImDrawCallback_ResetRenderState, nullptr);
}

PictureLayer::PictureLayer(const vk::raii::Device& device, const vk::raii::PhysicalDevice& physical, vk::RenderPass render_pass)
    : device_(device), physical_(physical) {
    // Nearest: a picture is drawn at its own size, texel for pixel, and the SOM's cells stay sharp.
    sampler_ = vk::raii::Sampler(device, vk::SamplerCreateInfo{.magFilter = vk::Filter::eNearest, .minFilter = vk::Filter::eNearest,
                                                               .addressModeU = vk::SamplerAddressMode::eClampToEdge,
                                                               .addressModeV = vk::SamplerAddressMode::eClampToEdge,
                                                               .addressModeW = vk::SamplerAddressMode::eClampToEdge});
    const vk::DescriptorSetLayoutBinding binding{.binding = 0, .descriptorType = vk::DescriptorType::eCombinedImageSampler, .descriptorCount = 1,
                                                 .stageFlags = vk::ShaderStageFlagBits::eFragment};
    set_layout_ = vk::raii::DescriptorSetLayout(device, vk::DescriptorSetLayoutCreateInfo{.bindingCount = 1, .pBindings = &binding});
    const vk::PushConstantRange push{vk::ShaderStageFlagBits::eVertex, 0, 4 * sizeof(float)};
    const vk::DescriptorSetLayout layouts[] = {*set_layout_};
    pipeline_layout_ = vk::raii::PipelineLayout(device, vk::PipelineLayoutCreateInfo{.setLayoutCount = 1, .pSetLayouts = layouts,
                                                                                    .pushConstantRangeCount = 1, .pPushConstantRanges = &push});
    const vk::raii::ShaderModule vert(device, vk::ShaderModuleCreateInfo{.codeSize = spirv::picture_vert.size_bytes(), .pCode = spirv::picture_vert.data()});
    const vk::raii::ShaderModule frag(device, vk::ShaderModuleCreateInfo{.codeSize = spirv::picture_frag.size_bytes(), .pCode = spirv::picture_frag.data()});
    const vk::PipelineShaderStageCreateInfo stages[] = {{.stage = vk::ShaderStageFlagBits::eVertex, .module = *vert, .pName = "main"},
                                                        {.stage = vk::ShaderStageFlagBits::eFragment, .module = *frag, .pName = "main"}};
    const vk::PipelineVertexInputStateCreateInfo no_vertices{};
    const vk::PipelineInputAssemblyStateCreateInfo triangles{.topology = vk::PrimitiveTopology::eTriangleList};
    const vk::PipelineViewportStateCreateInfo viewport{.viewportCount = 1, .scissorCount = 1};
    const vk::PipelineRasterizationStateCreateInfo raster{.cullMode = vk::CullModeFlagBits::eNone, .lineWidth = 1};
    const vk::PipelineMultisampleStateCreateInfo samples{.rasterizationSamples = vk::SampleCountFlagBits::e1};
    // Opaque: the picture replaces what the panel drew under it, as the old copy did.
    const vk::PipelineColorBlendAttachmentState opaque{.colorWriteMask = vk::ColorComponentFlagBits::eR | vk::ColorComponentFlagBits::eG |
                                                                         vk::ColorComponentFlagBits::eB | vk::ColorComponentFlagBits::eA};
    const vk::PipelineColorBlendStateCreateInfo blend{.attachmentCount = 1, .pAttachments = &opaque};
    const vk::DynamicState dynamic[] = {vk::DynamicState::eViewport, vk::DynamicState::eScissor};
    const vk::PipelineDynamicStateCreateInfo dynamic_state{.dynamicStateCount = 2, .pDynamicStates = dynamic};
    pipeline_ = vk::raii::Pipeline(device, nullptr,
                                   vk::GraphicsPipelineCreateInfo{.stageCount = 2, .pStages = stages, .pVertexInputState = &no_vertices,
                                                                  .pInputAssemblyState = &triangles, .pViewportState = &viewport,
                                                                  .pRasterizationState = &raster, .pMultisampleState = &samples,
                                                                  .pColorBlendState = &blend, .pDynamicState = &dynamic_state,
                                                                  .layout = *pipeline_layout_, .renderPass = render_pass, .subpass = 0});
    const vk::DescriptorPoolSize size{vk::DescriptorType::eCombinedImageSampler, static_cast<std::uint32_t>(slots_.size())};
    pool_ = vk::raii::DescriptorPool(device, vk::DescriptorPoolCreateInfo{.flags = vk::DescriptorPoolCreateFlagBits::eFreeDescriptorSet,
                                                                         .maxSets = static_cast<std::uint32_t>(slots_.size()), .poolSizeCount = 1,
                                                                         .pPoolSizes = &size});
    for (Slot& s : slots_) s.layer = this;
}

PictureHooks PictureLayer::hooks() {
    PictureHooks h;
    h.draw = &PictureLayer::draw;
    for (std::size_t i = 0; i < slots_.size(); ++i) h.slots[i] = &slots_[i];
    return h;
}

std::uint32_t PictureLayer::memory_type(std::uint32_t bits, vk::MemoryPropertyFlags want) const {
    const auto props = physical_.getMemoryProperties();
    for (std::uint32_t i = 0; i < props.memoryTypeCount; ++i)
        if ((bits & (1u << i)) && (props.memoryTypes[i].propertyFlags & want) == want) return i;
    throw DeviceError("no memory type for the viewer's panel pictures");
}

void PictureLayer::make_image(Slot& s, std::uint32_t width, std::uint32_t height) {
    // Called after the presenter waited for the last frame: nothing reads the old image.
    s.set = vk::raii::DescriptorSet(nullptr);
    s.view = vk::raii::ImageView(nullptr);
    s.image = vk::raii::Image(device_, vk::ImageCreateInfo{.imageType = vk::ImageType::e2D, .format = vk::Format::eR8G8B8A8Unorm,
                                                           .extent = {width, height, 1}, .mipLevels = 1, .arrayLayers = 1,
                                                           .samples = vk::SampleCountFlagBits::e1, .tiling = vk::ImageTiling::eOptimal,
                                                           .usage = vk::ImageUsageFlagBits::eTransferDst | vk::ImageUsageFlagBits::eSampled,
                                                           .initialLayout = vk::ImageLayout::eUndefined});
    const auto req = s.image.getMemoryRequirements();
    s.memory = vk::raii::DeviceMemory(device_, vk::MemoryAllocateInfo{.allocationSize = req.size, .memoryTypeIndex = memory_type(req.memoryTypeBits, {})});
    s.image.bindMemory(*s.memory, 0);
    s.view = vk::raii::ImageView(device_, vk::ImageViewCreateInfo{.image = *s.image, .viewType = vk::ImageViewType::e2D, .format = vk::Format::eR8G8B8A8Unorm,
                                                                  .subresourceRange = {vk::ImageAspectFlagBits::eColor, 0, 1, 0, 1}});
    const vk::DescriptorSetLayout layout = *set_layout_;
    s.set = std::move(vk::raii::DescriptorSets(device_, vk::DescriptorSetAllocateInfo{.descriptorPool = *pool_, .descriptorSetCount = 1, .pSetLayouts = &layout}).front());
    const vk::DescriptorImageInfo info{*sampler_, *s.view, vk::ImageLayout::eShaderReadOnlyOptimal};
    device_.updateDescriptorSets(vk::WriteDescriptorSet{.dstSet = *s.set, .dstBinding = 0, .descriptorCount = 1,
                                                        .descriptorType = vk::DescriptorType::eCombinedImageSampler, .pImageInfo = &info},
                                 {});
    s.width = width;
    s.height = height;
}

void PictureLayer::set(PictureSlot slot, const Pixels& p, const Rect& rect) {
    Slot& s = slots_[static_cast<std::size_t>(slot)];
    s.shown = p.width > 0 && p.height > 0 && rect.width > 0 && rect.height > 0;
    s.fresh = s.shown;
    s.rect = rect;
    if (!s.shown) return;
    if (s.width != p.width || s.height != p.height) make_image(s, p.width, p.height);
    s.rgba = p.rgba;
    for (std::size_t i = 3; i < s.rgba.size(); i += 4) s.rgba[i] = 255;  // as the window shows it: opaque
}

void PictureLayer::record_uploads(const vk::raii::CommandBuffer& cmd) {
    std::size_t bytes = 0;
    for (Slot& s : slots_)
        if (s.fresh) {
            s.staged_at = bytes;
            bytes += std::size_t{s.width} * s.height * 4;
        }
    if (bytes == 0) return;
    if (bytes > staging_size_) {
        staging_mapped_ = nullptr;
        staging_memory_ = vk::raii::DeviceMemory(nullptr);
        staging_ = vk::raii::Buffer(device_, vk::BufferCreateInfo{.size = bytes, .usage = vk::BufferUsageFlagBits::eTransferSrc});
        const auto req = staging_.getMemoryRequirements();
        staging_memory_ = vk::raii::DeviceMemory(device_, vk::MemoryAllocateInfo{.allocationSize = req.size,
                                                                                .memoryTypeIndex = memory_type(req.memoryTypeBits, vk::MemoryPropertyFlagBits::eHostVisible |
                                                                                                                                       vk::MemoryPropertyFlagBits::eHostCoherent)});
        staging_.bindMemory(*staging_memory_, 0);
        staging_mapped_ = staging_memory_.mapMemory(0, VK_WHOLE_SIZE);
        staging_size_ = bytes;
    }
    using S = vk::PipelineStageFlagBits;
    using A = vk::AccessFlagBits;
    for (Slot& s : slots_) {
        if (!s.fresh) continue;
        std::memcpy(static_cast<std::uint8_t*>(staging_mapped_) + s.staged_at, s.rgba.data(), s.rgba.size());
        const vk::ImageSubresourceRange all{vk::ImageAspectFlagBits::eColor, 0, 1, 0, 1};
        // The last frame's sampling of it is done (the presenter waited); its old texels are not kept.
        const vk::ImageMemoryBarrier to_copy{.srcAccessMask = {}, .dstAccessMask = A::eTransferWrite, .oldLayout = vk::ImageLayout::eUndefined,
                                             .newLayout = vk::ImageLayout::eTransferDstOptimal, .srcQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED,
                                             .dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED, .image = *s.image, .subresourceRange = all};
        cmd.pipelineBarrier(S::eTopOfPipe, S::eTransfer, {}, {}, {}, to_copy);
        cmd.copyBufferToImage(*staging_, *s.image, vk::ImageLayout::eTransferDstOptimal,
                              vk::BufferImageCopy{.bufferOffset = s.staged_at, .imageSubresource = {vk::ImageAspectFlagBits::eColor, 0, 0, 1},
                                                  .imageExtent = {s.width, s.height, 1}});
        // The UI pass's fragment shader samples it.
        const vk::ImageMemoryBarrier to_sample{.srcAccessMask = A::eTransferWrite, .dstAccessMask = A::eShaderRead,
                                               .oldLayout = vk::ImageLayout::eTransferDstOptimal, .newLayout = vk::ImageLayout::eShaderReadOnlyOptimal,
                                               .srcQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED, .dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED,
                                               .image = *s.image, .subresourceRange = all};
        cmd.pipelineBarrier(S::eTransfer, S::eFragmentShader, {}, {}, {}, to_sample);
        s.fresh = false;
    }
}

void PictureLayer::begin_ui(vk::CommandBuffer cmd, vk::Extent2D framebuffer, float display_x, float display_y, float scale_x, float scale_y) {
    cmd_ = cmd;
    extent_ = framebuffer;
    display_x_ = display_x;
    display_y_ = display_y;
    scale_x_ = scale_x;
    scale_y_ = scale_y;
}

void PictureLayer::draw(const ImDrawList*, const ImDrawCmd* c) {
    const Slot& s = *static_cast<const Slot*>(c->UserCallbackData);
    const PictureLayer& l = *s.layer;
    if (!s.shown || !l.cmd_) return;
    const auto fw = static_cast<float>(l.extent_.width), fh = static_cast<float>(l.extent_.height);
    // ImGui's clip rectangle (the panel's visible area) is the scissor, in framebuffer pixels.
    const float cx0 = std::clamp((c->ClipRect.x - l.display_x_) * l.scale_x_, 0.0f, fw), cy0 = std::clamp((c->ClipRect.y - l.display_y_) * l.scale_y_, 0.0f, fh);
    const float cx1 = std::clamp((c->ClipRect.z - l.display_x_) * l.scale_x_, 0.0f, fw), cy1 = std::clamp((c->ClipRect.w - l.display_y_) * l.scale_y_, 0.0f, fh);
    if (cx1 <= cx0 || cy1 <= cy0) return;
    const vk::Rect2D scissor{{static_cast<std::int32_t>(cx0), static_cast<std::int32_t>(cy0)},
                             {static_cast<std::uint32_t>(cx1 - cx0), static_cast<std::uint32_t>(cy1 - cy0)}};
    const vk::Viewport viewport{0, 0, fw, fh, 0, 1};
    auto ndc = [](float v, float size) { return 2 * v / size - 1; };
    const float x0 = (static_cast<float>(s.rect.x) - l.display_x_) * l.scale_x_, y0 = (static_cast<float>(s.rect.y) - l.display_y_) * l.scale_y_;
    const float rect[4] = {ndc(x0, fw), ndc(y0, fh), ndc(x0 + static_cast<float>(s.rect.width) * l.scale_x_, fw),
                           ndc(y0 + static_cast<float>(s.rect.height) * l.scale_y_, fh)};
    const vk::CommandBuffer cmd = l.cmd_;
    cmd.bindPipeline(vk::PipelineBindPoint::eGraphics, *l.pipeline_);
    cmd.bindDescriptorSets(vk::PipelineBindPoint::eGraphics, *l.pipeline_layout_, 0, *s.set, {});
    cmd.setViewport(0, viewport);
    cmd.setScissor(0, scissor);
    cmd.pushConstants(*l.pipeline_layout_, vk::ShaderStageFlagBits::eVertex, 0, sizeof rect, rect);
    cmd.draw(6, 1, 0, 0);
}

}  // namespace vistf::viewer
