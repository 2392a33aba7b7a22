// The Vulkan plumbing itself: device choice, validation capture, buffers, 3-D images with
// chunked staging, limits, timestamps.
#include <cstring>
#include <numeric>

#include "engine/gpu/buffer.hpp"
#include "engine/gpu/gpu_timer.hpp"
#include "engine/gpu/image3d.hpp"
#include "tests/support/gpu_env.hpp"

using namespace vistf;
using vistf::test::GpuTest;

TEST_F(GpuTest, ContextUsesValidationAndAComputeQueue) {
    EXPECT_TRUE(ctx().validation_enabled());
    EXPECT_FALSE(ctx().device_name().empty());
}

TEST_F(GpuTest, ValidationMessagesAreCaught) {
    // A zero-sized buffer is invalid usage (VUID-VkBufferCreateInfo-size-00912): the layer
    // must report it, proving that GpuTest would fail a test that misuses the API.
    VkBufferCreateInfo info{};
    info.sType = VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO;
    info.size = 0;
    info.usage = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT;
    VkBuffer buffer = VK_NULL_HANDLE;
    const VkDevice device = *ctx().device();
    const auto create = reinterpret_cast<PFN_vkCreateBuffer>(ctx().device().getProcAddr("vkCreateBuffer"));
    const VkResult r = create(device, &info, nullptr, &buffer);
    if (r == VK_SUCCESS && buffer) reinterpret_cast<PFN_vkDestroyBuffer>(ctx().device().getProcAddr("vkDestroyBuffer"))(device, buffer, nullptr);
    const auto messages = ctx().validation_messages();
    ASSERT_FALSE(messages.empty()) << "the validation layer reported nothing for a zero-sized buffer";
    EXPECT_NE(messages[0].find("size"), std::string::npos) << messages[0];
    mutable_ctx().clear_validation_messages();
}

TEST_F(GpuTest, BuffersRoundTripThroughEveryMemoryUse) {
    std::vector<std::uint32_t> data(10000);
    std::iota(data.begin(), data.end(), 7u);
    for (auto use : {gpu::MemoryUse::device, gpu::MemoryUse::upload, gpu::MemoryUse::readback}) {
        gpu::Buffer b(ctx(), data.size() * 4, vk::BufferUsageFlagBits::eStorageBuffer, use);
        b.upload_span(std::span<const std::uint32_t>(data));
        EXPECT_EQ(b.download_vector<std::uint32_t>(data.size()), data);
        // In place where the host maps it (every use on lavapipe; not device data under
        // VISTF_MEMORY=discrete), the same words without a copy.
        const auto in_place = b.read_in_place();
        if (b.mapped()) {
            ASSERT_EQ(in_place.size(), data.size() * 4);
            EXPECT_EQ(std::memcmp(in_place.data(), data.data(), in_place.size()), 0);
        } else {
            EXPECT_TRUE(in_place.empty());
        }
    }
}

TEST_F(GpuTest, StorageBufferLimitGivesAClearError) {
    const vk::DeviceSize too_big = vk::DeviceSize{ctx().limits().maxStorageBufferRange} + 4096;
    try {
        gpu::Buffer b(ctx(), too_big, vk::BufferUsageFlagBits::eStorageBuffer, gpu::MemoryUse::device);
        FAIL() << "a buffer over maxStorageBufferRange was created";
    } catch (const DeviceError& e) {
        EXPECT_NE(std::string(e.what()).find("maxStorageBufferRange"), std::string::npos) << e.what();
    }
}

TEST_F(GpuTest, ImageDimensionLimitGivesAClearError) {
    const std::uint32_t too_wide = ctx().limits().maxImageDimension3D + 1;
    try {
        gpu::Image3D img(ctx(), {too_wide, 1, 1}, vk::Format::eR8Unorm);
        FAIL() << "an image over maxImageDimension3D was created";
    } catch (const DeviceError& e) {
        EXPECT_NE(std::string(e.what()).find("maxImageDimension3D"), std::string::npos) << e.what();
    }
}

TEST_F(GpuTest, Image3DRoundTripsInSlabs) {
    // 64 x 48 x 40 u16 with a 16 KiB staging buffer: 2 slices per slab, 20 slabs.
    const std::array<std::uint32_t, 3> ext{64, 48, 40};
    std::vector<std::uint16_t> texels(static_cast<std::size_t>(ext[0]) * ext[1] * ext[2]);
    for (std::size_t i = 0; i < texels.size(); ++i) texels[i] = static_cast<std::uint16_t>(i * 2654435761u >> 16);
    gpu::Image3D img(ctx(), ext, vk::Format::eR16Unorm);
    img.upload(std::as_bytes(std::span(texels)), 16 << 10);
    const auto back = img.download(16 << 10);
    ASSERT_EQ(back.size(), texels.size() * 2);
    EXPECT_EQ(std::memcmp(back.data(), texels.data(), back.size()), 0);
}

TEST_F(GpuTest, TimestampsMeasureSubmittedWork) {
    gpu::GpuTimer timer(ctx(), 2);
    if (!timer.supported()) GTEST_SKIP() << "skipped: the queue has no timestamps";
    gpu::Buffer b(ctx(), 1 << 20, vk::BufferUsageFlagBits::eStorageBuffer, gpu::MemoryUse::device);
    ctx().submit_and_wait([&](vk::CommandBuffer cmd) {
        timer.reset(cmd);
        timer.mark(cmd, 0);
        cmd.fillBuffer(b.handle(), 0, VK_WHOLE_SIZE, 42);
        timer.mark(cmd, 1);
    });
    const auto s = timer.seconds(0, 1);
    ASSERT_TRUE(s);
    EXPECT_GE(*s, 0.0);
    EXPECT_LT(*s, 10.0);
}

TEST_F(GpuTest, DiscreteMemoryEmulationTakesTheStagingPaths) {
    // VISTF_MEMORY=discrete: device data is never mapped, so uploads and readbacks go through
    // staging copies and their barriers, as on a discrete GPU (under sync validation here).
    gpu::ContextOptions o;
    o.validation = true;
    o.emulate_discrete_memory = true;
    const gpu::Context discrete(o);
    EXPECT_FALSE(discrete.maps_device_memory());
    gpu::Buffer device(discrete, 64, vk::BufferUsageFlagBits::eStorageBuffer, gpu::MemoryUse::device);
    EXPECT_TRUE(device.read_in_place().empty());  // read through staging, as on a discrete GPU
    EXPECT_EQ(device.mapped(), nullptr);
    std::vector<std::uint32_t> values(16);
    for (std::uint32_t i = 0; i < 16; ++i) values[i] = 3 * i + 1;
    device.upload(std::as_bytes(std::span(values)));
    EXPECT_EQ(device.download_vector<std::uint32_t>(16), values);
    gpu::Buffer upload(discrete, 64, vk::BufferUsageFlagBits::eStorageBuffer, gpu::MemoryUse::upload);
    EXPECT_NE(upload.mapped(), nullptr);  // host data stays mapped
    for (const auto& m : discrete.validation_messages()) ADD_FAILURE() << "validation message: " << m;
    // The suite's own context follows VISTF_MEMORY (CTest runs the GPU suite both ways).
    const char* env = std::getenv("VISTF_MEMORY");
    EXPECT_EQ(ctx().maps_device_memory(), !(env && std::string(env) == "discrete"));
}

TEST_F(GpuTest, AllocationLimitGivesAClearError) {
    // maxMemoryAllocationSize, capped at 1 MiB so that the limit is reached cheaply.
    gpu::ContextOptions o;
    o.validation = true;
    o.max_allocation_bytes = 1 << 20;
    const gpu::Context small(o);
    EXPECT_EQ(small.max_allocation(), vk::DeviceSize{1} << 20);
    gpu::Buffer fits(small, 1 << 19, vk::BufferUsageFlagBits::eStorageBuffer, gpu::MemoryUse::device);
    try {
        gpu::Buffer b(small, 2 << 20, vk::BufferUsageFlagBits::eStorageBuffer, gpu::MemoryUse::device);
        FAIL() << "a buffer over maxMemoryAllocationSize was created";
    } catch (const DeviceError& e) {
        EXPECT_NE(std::string(e.what()).find("maxMemoryAllocationSize"), std::string::npos) << e.what();
    }
    try {
        gpu::Image3D img(small, {128, 128, 128}, vk::Format::eR8Unorm);
        FAIL() << "an image over maxMemoryAllocationSize was created";
    } catch (const DeviceError& e) {
        EXPECT_NE(std::string(e.what()).find("128 x 128 x 128 3-D image"), std::string::npos) << e.what();
    }
    for (const auto& m : small.validation_messages()) ADD_FAILURE() << "validation message: " << m;
}

TEST_F(GpuTest, DeviceChoiceReportsMemoryAndAllocationSize) {
    bool chosen = false;
    for (const auto& d : gpu::survey_devices(gpu::ContextOptions{})) {
        if (!d.chosen) continue;
        chosen = true;
        EXPECT_GE(d.max_allocation, std::uint64_t{128} << 20) << d.name;
        EXPECT_GE(d.device_memory, std::uint64_t{512} << 20) << d.name;
        EXPECT_EQ(d.name, ctx().device_name());
        EXPECT_EQ(d.max_allocation, ctx().max_allocation());
    }
    EXPECT_TRUE(chosen);
    EXPECT_LE(ctx().device_memory_budget(), ctx().largest_device_heap());
}
