// The presenter's frames: the views and pictures copied into the swapchain image, the UI drawn
// over them, the submit and present, and screenshots read back.
#include "ui/viewer/presenter_impl.hpp"

namespace vistf::viewer {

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
    using S = vk::PipelineStageFlagBits;
    using A = vk::AccessFlagBits;
    cmd.begin(vk::CommandBufferBeginInfo{.flags = vk::CommandBufferUsageFlagBits::eOneTimeSubmit});
    // The acquire semaphore is waited on at the transfer stage, where the image is first used.
    barrier(vk::ImageLayout::eUndefined, vk::ImageLayout::eTransferDstOptimal, S::eTransfer, {}, S::eTransfer, A::eTransferWrite);
    cmd.clearColorImage(image, vk::ImageLayout::eTransferDstOptimal, vk::ClearColorValue{std::array<float, 4>{0.06f, 0.06f, 0.07f, 1.0f}}, all);
    barrier(vk::ImageLayout::eTransferDstOptimal, vk::ImageLayout::eTransferDstOptimal, S::eTransfer, A::eTransferWrite, S::eTransfer, A::eTransferWrite);
    for (const Blit& b : blits)
        cmd.copyBufferToImage(*staging.buffer, image, vk::ImageLayout::eTransferDstOptimal,
                              vk::BufferImageCopy{.bufferOffset = b.offset, .bufferRowLength = b.row_length, .bufferImageHeight = 0,
                                                  .imageSubresource = {vk::ImageAspectFlagBits::eColor, 0, 0, 1}, .imageOffset = b.at,
                                                  .imageExtent = b.extent});
    pictures->record_uploads(cmd);
    barrier(vk::ImageLayout::eTransferDstOptimal, vk::ImageLayout::eColorAttachmentOptimal, S::eTransfer, A::eTransferWrite, S::eColorAttachmentOutput,
            A::eColorAttachmentRead | A::eColorAttachmentWrite);
    const vk::Framebuffer fb = *framebuffers[image_index];
    cmd.beginRenderPass(vk::RenderPassBeginInfo{.renderPass = *render_pass, .framebuffer = fb, .renderArea = {{0, 0}, extent}}, vk::SubpassContents::eInline);
    if (draw) {
        pictures->begin_ui(*cmd, extent, draw->DisplayPos.x, draw->DisplayPos.y, draw->FramebufferScale.x, draw->FramebufferScale.y);
        ImGui_ImplVulkan_RenderDrawData(draw, static_cast<VkCommandBuffer>(*cmd));
    }
    cmd.endRenderPass();
    vk::ImageLayout now = vk::ImageLayout::eColorAttachmentOptimal;
    vk::PipelineStageFlags last_stage = S::eColorAttachmentOutput;
    vk::AccessFlags last_access = A::eColorAttachmentWrite;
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

PictureHooks Presenter::picture_hooks() { return impl_->pictures->hooks(); }

void Presenter::picture(PictureSlot slot, const Pixels& pixels, const Rect& rect) {
    if (impl_->in_frame) impl_->pictures->set(slot, pixels, rect);
}

void Presenter::blit(const Pixels& p, int x, int y) {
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
    m.blits.push_back({offset, {x0, y0, 0}, {w, h, 1}, w});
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
