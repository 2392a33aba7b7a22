// RenderParams is shared by C++ and GLSL: every field must sit at the same offset in the C++
// struct, in raycast.comp's uniform block (std140) and in visibility.comp's views buffer
// (std430). glslang's reflection of the compiled shaders (written at build time) is the truth.
#include <gtest/gtest.h>

#include <fstream>
#include <map>
#include <regex>
#include <string>

#include "engine/render/render_params.hpp"

using namespace vistf;

namespace {

// "prefix.name: offset N, ..." lines of the reflection whose member path starts with `prefix`.
std::map<std::string, std::size_t> reflected_offsets(const std::string& prefix, std::size_t* stride = nullptr) {
    std::ifstream in(VISTF_RENDER_PARAMS_REFLECTION);
    EXPECT_TRUE(in) << "cannot read " << VISTF_RENDER_PARAMS_REFLECTION;
    const std::regex line("^" + std::regex_replace(prefix, std::regex(R"([\[\]\.])"), R"(\$&)") +
                          R"(([a-z_0-9]+): offset (\d+),.*?(topLevelArrayStride (\d+))?$)");
    std::map<std::string, std::size_t> out;
    std::string text;
    while (std::getline(in, text)) {
        std::smatch m;
        if (!std::regex_match(text, m, line)) continue;
        out[m[1]] = std::stoul(m[2]);
        if (stride && m[4].matched) *stride = std::stoul(m[4]);
    }
    return out;
}

void expect_same_layout(const std::map<std::string, std::size_t>& glsl, const char* where) {
    std::size_t named = 0;
    for (const auto& f : kRenderParamsFields) {
        const auto it = glsl.find(f.name);
        if (it == glsl.end()) {
            ADD_FAILURE() << where << ": the shader's RenderParams has no field " << f.name;
            continue;
        }
        EXPECT_EQ(it->second, f.offset) << where << ": field " << f.name;
        ++named;
    }
    // Every shader field is either named in C++ or padding.
    for (const auto& field : glsl) {
        const std::string& name = field.first;  // a plain reference: clang 14 cannot capture a structured binding
        const auto offset = field.second;
        if (name.rfind("pad", 0) == 0) continue;
        EXPECT_TRUE(std::any_of(std::begin(kRenderParamsFields), std::end(kRenderParamsFields), [&](const auto& f) { return name == f.name; }))
            << where << ": shader field " << name << " (offset " << offset << ") is missing from kRenderParamsFields";
    }
    EXPECT_EQ(named, std::size(kRenderParamsFields));
}

}  // namespace

TEST(RenderParamsLayout, UniformBlockMatchesTheCppStruct) { expect_same_layout(reflected_offsets("p."), "raycast.comp (std140)"); }

TEST(RenderParamsLayout, ViewsBufferMatchesTheCppStruct) {
    std::size_t stride = 0;
    expect_same_layout(reflected_offsets("views[0].", &stride), "visibility.comp (std430)");
    EXPECT_EQ(stride, sizeof(RenderParams)) << "array stride of the views buffer";
}

TEST(RenderParamsLayout, FieldsAreInOrderAndDoNotOverlap) {
    for (std::size_t i = 1; i < std::size(kRenderParamsFields); ++i)
        EXPECT_LT(kRenderParamsFields[i - 1].offset, kRenderParamsFields[i].offset) << kRenderParamsFields[i].name;
}
