#pragma once
// The Vulkan context shared by all GPU tests: lavapipe (pinned through VK_DRIVER_FILES by
// CTest), with the validation layers on. Every GPU test derives from GpuTest, which fails
// the test on any validation message. Without a usable device the tests skip with the
// reason — except in CI (CI=true), where they fail so a broken driver setup cannot pass.
#include <cstdlib>
#include <memory>
#include <string>

#include <gtest/gtest.h>

#include "engine/gpu/context.hpp"
#include "engine/util/errors.hpp"
#include "tests/support/image_compare.hpp"

namespace vistf::test {

struct GpuState {
    std::unique_ptr<gpu::Context> ctx;
    std::string error;
};

inline GpuState& gpu_state() {
    static GpuState state = [] {
        GpuState s;
        try {
            gpu::ContextOptions o = gpu::with_environment({});
            o.validation = true;
            s.ctx = std::make_unique<gpu::Context>(o);
        } catch (const std::exception& e) {
            s.error = e.what();
        }
        return s;
    }();
    return state;
}

/// lavapipe computes exactly what the C++ references compute (both are LLVM code without
/// fused multiply-adds where the shaders say `precise`), so tests assert equality there;
/// other drivers keep the documented tolerance.
inline bool is_exact_driver(const gpu::Context& ctx) { return ctx.device_name().find("llvmpipe") != std::string::npos; }
inline ImageTolerance reference_image_tolerance(const gpu::Context& ctx) { return is_exact_driver(ctx) ? ImageTolerance::exact() : ImageTolerance{}; }

inline bool in_ci() {
    const char* ci = std::getenv("CI");
    return ci && std::string(ci) == "true";
}

class GpuTest : public ::testing::Test {
protected:
    void SetUp() override {
        auto& s = gpu_state();
        if (!s.ctx) {
            if (in_ci()) FAIL() << "no usable Vulkan device in CI: " << s.error;
            GTEST_SKIP() << "skipped: no usable Vulkan device: " << s.error;
        }
        ctx_ = s.ctx.get();
        ctx_->clear_validation_messages();
    }
    void TearDown() override {
        if (!ctx_) return;
        for (const auto& m : ctx_->validation_messages()) ADD_FAILURE() << "validation message: " << m;
        ctx_->clear_validation_messages();
    }
    const gpu::Context& ctx() const { return *ctx_; }
    gpu::Context& mutable_ctx() { return *ctx_; }
    bool exact_driver() const { return ctx_ && is_exact_driver(*ctx_); }
    /// Relative tolerance of a quantity the references compute: 0 on lavapipe, else `loose`.
    double reference_tolerance(double loose) const { return exact_driver() ? 0.0 : loose; }
    /// Image tolerance against the reference renderer: exact on lavapipe.
    ImageTolerance reference_tolerance() const { return reference_image_tolerance(*ctx_); }

private:
    gpu::Context* ctx_ = nullptr;
};

}  // namespace vistf::test
