// gpu::Sequence: recorded once, submitted again and again (each submission runs the recorded
// commands anew), a reusable fence, misuse refused, timestamps readable after await.
#include <array>

#include "engine/gpu/barriers.hpp"
#include "engine/gpu/buffer.hpp"
#include "engine/gpu/sequence.hpp"
#include "tests/support/gpu_env.hpp"

using namespace vistf;
using vistf::test::GpuTest;

TEST_F(GpuTest, SequenceRunsItsRecordingOnEverySubmission) {
    gpu::Buffer buf(ctx(), 16, vk::BufferUsageFlagBits::eStorageBuffer | vk::BufferUsageFlagBits::eTransferDst, gpu::MemoryUse::readback);
    gpu::Sequence seq(ctx(), 2);
    seq.record([&](vk::CommandBuffer cmd) {
        seq.mark(cmd, 0);
        cmd.fillBuffer(buf.handle(), 0, VK_WHOLE_SIZE, 7u);
        gpu::barrier::transfer_to_host(cmd);
        seq.mark(cmd, 1);
    });
    for (int round = 0; round < 3; ++round) {
        buf.upload_span(std::span<const std::uint32_t>(std::array<std::uint32_t, 4>{0, 0, 0, 0}));
        seq.submit();
        EXPECT_TRUE(seq.in_flight());
        seq.await();
        EXPECT_EQ(buf.download_vector<std::uint32_t>(4), (std::vector<std::uint32_t>{7, 7, 7, 7})) << "round " << round;
        if (const auto s = seq.seconds(0, 1)) {
            EXPECT_GE(*s, 0.0);
        }
    }
    EXPECT_EQ(seq.submissions(), 3u);
    seq.await();  // nothing in flight: a no-op
}

TEST_F(GpuTest, SequenceRefusesMisuse) {
    gpu::Sequence seq(ctx());
    EXPECT_THROW(seq.submit(), std::logic_error);  // nothing recorded
    seq.record([](vk::CommandBuffer) {});
    seq.submit();
    EXPECT_THROW(seq.submit(), std::logic_error);  // not awaited
    EXPECT_THROW(seq.record([](vk::CommandBuffer) {}), std::logic_error);
    seq.await();
    seq.run();
    EXPECT_EQ(seq.submissions(), 2u);
}
