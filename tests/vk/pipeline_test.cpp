// Pipelines built from reflected SPIR-V: a compute round trip, a raster round trip checked against the
// rasterization rules, and the on-disk pipeline cache.
#include <sys/stat.h>

#include <gtest/gtest.h>

#include <array>
#include <cstring>
#include <fstream>

#include "core/log.h"
#include "gpu_test.h"
#include "shader/compiler.h"
#include "shader/embedded.h"
#include "shared/test_pattern.h"
#include "shared/test_triangle.h"
#include "vk/commands.h"
#include "vk/pipeline.h"
#include "vk/resources.h"

namespace prism::vk {
namespace {

using test::gpu;

TEST(Compute, PatternShaderWritesBufferAndImageExactly) {
    Context& ctx = gpu();
    auto pipeline = createComputePipeline(ctx, shader::embedded("test/pattern.comp"), "pattern");
    ASSERT_TRUE(pipeline) << pipeline.error();
    const gpu::PatternParams params{37, 23, 42};  // not multiples of the 8x8 group: the edge guard matters
    Buffer values(ctx, {params.width * params.height * 4,
                        VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_SRC_BIT, MemoryUsage::GpuOnly, "values"});
    Image image(ctx, {VK_FORMAT_R32_UINT, params.width, params.height, 1, 1, false, VK_SAMPLE_COUNT_1_BIT,
                      VK_IMAGE_USAGE_STORAGE_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT, "pattern image"});
    ctx.submitAndWait([&](VkCommandBuffer cmd) {
        imageBarrier(cmd, image, {VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_GENERAL, VK_PIPELINE_STAGE_2_NONE,
                                  VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_NONE, VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT});
        pipeline->bind(cmd);
        Descriptors(*pipeline)
            .buffer(PRISM_PATTERN_BINDING_VALUES, values)
            .image(PRISM_PATTERN_BINDING_IMAGE, image.view(), VK_IMAGE_LAYOUT_GENERAL)
            .push(cmd);
        pipeline->pushConstants(cmd, params);
        vkCmdDispatch(cmd, (params.width + 7) / 8, (params.height + 7) / 8, 1);
    });
    auto fromBuffer = readbackBuffer(ctx, values);
    auto fromImage = readbackImage(ctx, image, 0, VK_IMAGE_LAYOUT_GENERAL);
    ASSERT_EQ(fromBuffer.size(), fromImage.size());
    int mismatches = 0;
    for (uint32_t y = 0; y < params.height; ++y)
        for (uint32_t x = 0; x < params.width; ++x) {
            const uint32_t expected = gpu::patternValue(x, y, params.seed);
            uint32_t b, i;
            std::memcpy(&b, fromBuffer.data() + 4 * (y * params.width + x), 4);
            std::memcpy(&i, fromImage.data() + 4 * (y * params.width + x), 4);
            mismatches += (b != expected) + (i != expected);
        }
    EXPECT_EQ(mismatches, 0);
}

// --- Raster ---------------------------------------------------------------------------------------------------

struct V2 { double x, y; };

// Coverage of the pixel centre p by triangle t in framebuffer coordinates (y down), with the top-left rule:
// a centre exactly on an edge is covered only if that edge is a top edge (horizontal, interior below) or a
// left edge (interior to its right).
bool covers(const std::array<V2, 3>& t, V2 p) {
    const double area = (t[1].x - t[0].x) * (t[2].y - t[0].y) - (t[1].y - t[0].y) * (t[2].x - t[0].x);
    for (int i = 0; i < 3; ++i) {
        const V2 a = t[i], b = t[(i + 1) % 3], c = t[(i + 2) % 3];
        double e = (b.x - a.x) * (p.y - a.y) - (b.y - a.y) * (p.x - a.x);
        if (area < 0) e = -e;
        if (e < 0) return false;
        if (e == 0) {
            bool topLeft;
            if (a.y == b.y) topLeft = c.y > a.y;
            else topLeft = c.x > a.x + (c.y - a.y) * (b.x - a.x) / (b.y - a.y);
            if (!topLeft) return false;
        }
    }
    return true;
}

class Raster : public ::testing::Test {
protected:
    static constexpr uint32_t kSize = 32;
    static constexpr VkFormat kFormat = VK_FORMAT_R32G32B32A32_SFLOAT;

    // Draws the triangles (framebuffer coordinates) with one colour each and additive blending; returns RGBA.
    std::vector<float> draw(const std::vector<std::array<V2, 3>>& triangles, const gpu::vec4& colour, BlendMode blend) {
        Context& ctx = gpu();
        GraphicsPipelineDesc d;
        d.vertex = shader::embedded("test/triangle.vert");
        d.fragment = shader::embedded("test/triangle.frag");
        d.name = "triangle";
        d.colorFormats = {kFormat};
        d.blend = blend;
        auto pipeline = createGraphicsPipeline(ctx, d);
        EXPECT_TRUE(pipeline) << pipeline.error();
        if (!pipeline) return {};
        Image target(ctx, {kFormat, kSize, kSize, 1, 1, false, VK_SAMPLE_COUNT_1_BIT,
                           VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT, "raster target"});
        ctx.submitAndWait([&](VkCommandBuffer cmd) {
            imageBarrier(cmd, target, {VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL,
                                       VK_PIPELINE_STAGE_2_NONE, VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT,
                                       VK_ACCESS_2_NONE, VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT | VK_ACCESS_2_COLOR_ATTACHMENT_READ_BIT});
            VkRenderingAttachmentInfo attachment{VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO};
            attachment.imageView = target.view();
            attachment.imageLayout = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL;
            attachment.loadOp = VK_ATTACHMENT_LOAD_OP_CLEAR;
            attachment.storeOp = VK_ATTACHMENT_STORE_OP_STORE;
            VkRenderingInfo info{VK_STRUCTURE_TYPE_RENDERING_INFO};
            info.renderArea = {{0, 0}, {kSize, kSize}};
            info.layerCount = 1;
            info.colorAttachmentCount = 1;
            info.pColorAttachments = &attachment;
            vkCmdBeginRendering(cmd, &info);
            pipeline->bind(cmd);
            VkViewport vp{0, 0, float(kSize), float(kSize), 0, 1};
            VkRect2D scissor{{0, 0}, {kSize, kSize}};
            vkCmdSetViewport(cmd, 0, 1, &vp);
            vkCmdSetScissor(cmd, 0, 1, &scissor);
            for (auto& t : triangles) {
                gpu::TriangleParams p{};
                for (int i = 0; i < 3; ++i)  // framebuffer -> clip space
                    p.positions[i] = {float(t[i].x / kSize * 2 - 1), float(t[i].y / kSize * 2 - 1), 0.5f, 1.0f};
                p.colour = colour;
                pipeline->pushConstants(cmd, p);
                vkCmdDraw(cmd, 3, 1, 0, 0);
            }
            vkCmdEndRendering(cmd);
            imageBarrier(cmd, target, {VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL,
                                       VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT, VK_PIPELINE_STAGE_2_COPY_BIT,
                                       VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT, VK_ACCESS_2_TRANSFER_READ_BIT});
        });
        auto bytes = readbackImage(ctx, target, 0, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL);
        std::vector<float> rgba(bytes.size() / 4);
        std::memcpy(rgba.data(), bytes.data(), bytes.size());
        return rgba;
    }
};

// Vertices on pixel centres: the top, left and diagonal edges pass exactly through sample points.
const std::array<V2, 3> kUpperLeft = {V2{4.5, 4.5}, V2{28.5, 4.5}, V2{4.5, 28.5}};
const std::array<V2, 3> kLowerRight = {V2{28.5, 4.5}, V2{28.5, 28.5}, V2{4.5, 28.5}};

TEST_F(Raster, CoverageAndColourFollowTheTopLeftRule) {
    const gpu::vec4 colour{0.25f, 0.5f, 0.75f, 1.0f};
    auto rgba = draw({kUpperLeft}, colour, BlendMode::None);
    ASSERT_EQ(rgba.size(), size_t(kSize * kSize * 4));
    int wrong = 0, covered = 0;
    for (uint32_t y = 0; y < kSize; ++y)
        for (uint32_t x = 0; x < kSize; ++x) {
            const V2 p{x + 0.5, y + 0.5};
            const bool expect = covers(kUpperLeft, p);
            const float* px = &rgba[4 * (y * kSize + x)];
            const bool got = px[3] != 0.0f;
            if (got != expect) {
                ++wrong;
                ADD_FAILURE() << "pixel (" << x << "," << y << ") covered=" << got << " expected " << expect;
            }
            if (got) {
                ++covered;
                EXPECT_EQ(px[0], colour.x);
                EXPECT_EQ(px[1], colour.y);
                EXPECT_EQ(px[2], colour.z);
            }
        }
    EXPECT_EQ(wrong, 0);
    // Centres (i+.5, j+.5) with i, j >= 4 (top row and left column are in) and i + j <= 31 (the diagonal
    // i + j = 32 is a right edge, out): 24 + 23 + ... + 1.
    EXPECT_EQ(covered, 24 * 25 / 2);
}

TEST_F(Raster, SharedEdgeCoversEachSampleExactlyOnce) {
    auto rgba = draw({kUpperLeft, kLowerRight}, {1, 1, 1, 1}, BlendMode::Additive);
    ASSERT_EQ(rgba.size(), size_t(kSize * kSize * 4));
    int twice = 0, missing = 0;
    for (uint32_t y = 0; y < kSize; ++y)
        for (uint32_t x = 0; x < kSize; ++x) {
            const float count = rgba[4 * (y * kSize + x)];
            const bool inSquare = covers(kUpperLeft, {x + 0.5, y + 0.5}) || covers(kLowerRight, {x + 0.5, y + 0.5});
            twice += count > 1.5f;
            missing += inSquare && count < 0.5f;
        }
    EXPECT_EQ(twice, 0) << "a sample on the shared diagonal was drawn by both triangles";
    EXPECT_EQ(missing, 0);
}

// --- What the caller binds (PipelineBinds) ----------------------------------------------------------------------

std::vector<uint32_t> compileFragment(const char* source) {
    auto compiled = shader::compileSource(source, "edit.frag", shader::Stage::Fragment);
    EXPECT_TRUE(compiled) << compiled.error();
    return compiled ? compiled->spirv : std::vector<uint32_t>{};
}

// The triangle test's vertex stage (64 bytes of push constants, no descriptors) with `fragment`, as a caller
// that binds a uniform buffer at 0 and pushes TriangleParams.
GraphicsPipelineDesc triangleWith(std::span<const uint32_t> fragment) {
    GraphicsPipelineDesc d;
    d.vertex = shader::embedded("test/triangle.vert");
    d.fragment = fragment;
    d.name = "triangle";
    d.vertexFile = "test/triangle.vert";
    d.fragmentFile = "edit.frag";
    d.colorFormats = {VK_FORMAT_R8G8B8A8_UNORM};
    d.binds = PipelineBinds{{{0, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, 1}}, sizeof(gpu::TriangleParams)};
    return d;
}

// Both the check and the create function refuse, with the same one-line error and no Vulkan call (the net
// fails the test on any validation message).
void expectRefused(const GraphicsPipelineDesc& d, const std::string& error) {
    Context& ctx = gpu();
    Status checked = checkGraphicsPipeline(ctx, d);
    ASSERT_FALSE(checked);
    EXPECT_EQ(checked.error(), error);
    auto created = createGraphicsPipeline(ctx, d);
    ASSERT_FALSE(created);
    EXPECT_EQ(created.error(), error);
}

TEST(PipelineBinds, PushConstantsPastThoseThePipelinePushesAreRefused) {
    const auto fs = compileFragment(R"(#version 460
layout(push_constant) uniform P { vec4 a[64]; } pc;
layout(location = 0) out vec4 outColor;
void main() { outColor = pc.a[63]; }
)");
    GraphicsPipelineDesc d = triangleWith(fs);
    expectRefused(d, "edit.frag: the push-constant block ends at byte 1024; the triangle pipeline pushes 64 bytes");
    // Without PipelineBinds: the device's limit (lavapipe's is 128 bytes, the least Vulkan allows).
    d.binds.reset();
    const uint32_t limit = gpu().properties().limits.maxPushConstantsSize;
    ASSERT_LT(limit, 1024u);
    expectRefused(d, "edit.frag: the push-constant block ends at byte 1024, past the device's limit of " +
                         std::to_string(limit) + " bytes");
}

TEST(PipelineBinds, BindingsThePipelineDoesNotBindAreRefused) {
    const auto extra = compileFragment(R"(#version 460
layout(set = 0, binding = 13) uniform sampler2D extra;
layout(location = 0) out vec4 outColor;
void main() { outColor = vec4(1.0, 0.55, 0.1, 0.7) * texture(extra, vec2(0.5)); }
)");
    expectRefused(triangleWith(extra), "edit.frag: 'extra' (combined image sampler) at set 0 binding 13 is not bound "
                                       "by the triangle pipeline (it binds set 0: 0 uniform buffer)");
    const auto otherSet = compileFragment(R"(#version 460
layout(set = 1, binding = 0) uniform U { vec4 c; } u;
layout(location = 0) out vec4 outColor;
void main() { outColor = u.c; }
)");
    expectRefused(triangleWith(otherSet), "edit.frag: 'u' (uniform buffer) at set 1 binding 0 is not bound by the "
                                          "triangle pipeline (it binds set 0: 0 uniform buffer)");
    const auto retyped = compileFragment(R"(#version 460
layout(set = 0, binding = 0) buffer B { vec4 c; } b;
layout(location = 0) out vec4 outColor;
void main() { outColor = b.c; }
)");
    expectRefused(triangleWith(retyped),
                  "edit.frag: 'b' at set 0 binding 0 is a storage buffer; the triangle pipeline binds a uniform buffer there");
    const auto array = compileFragment(R"(#version 460
layout(set = 0, binding = 0) uniform U { vec4 c; } u[2];
layout(location = 0) out vec4 outColor;
void main() { outColor = u[1].c; }
)");
    expectRefused(triangleWith(array), "edit.frag: 'u' at set 0 binding 0 is a uniform buffer[2]; the triangle pipeline "
                                       "binds a uniform buffer there");
}

TEST(PipelineBinds, StagesThatDoNotMatchAreRefused) {
    const auto fs = compileFragment(R"(#version 460
layout(location = 0) in vec3 inSky;
layout(location = 0) out vec4 outColor;
void main() { outColor = vec4(inSky, 1.0); }
)");
    expectRefused(triangleWith(fs), "edit.frag: input location 0 vec3 'inSky' is not an output of test/triangle.vert "
                                    "(its outputs: none)");
}

// The layout is what the caller binds, also where the shader declares less: a binding it does not use is written
// and pushed without a validation message, and the shader's push constants lie within the caller's bytes.
TEST(PipelineBinds, LayoutIsWhatTheCallerBinds) {
    Context& ctx = gpu();
    ComputePipelineDesc d;
    d.spirv = shader::embedded("test/pattern.comp");
    d.name = "pattern";
    d.binds = PipelineBinds{{{PRISM_PATTERN_BINDING_VALUES, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 1},
                             {PRISM_PATTERN_BINDING_IMAGE, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, 1},
                             {7, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, 1}},
                            32};
    ASSERT_TRUE(checkComputePipeline(ctx, d));
    auto pipeline = createComputePipeline(ctx, d);
    ASSERT_TRUE(pipeline) << pipeline.error();
    EXPECT_EQ(pipeline->reflection().bindings.size(), 3u);
    EXPECT_EQ(pipeline->reflection().pushConstants.size, 32u);
    struct Push {
        gpu::PatternParams params;
        uint32_t unused[5];
    } push{{9, 5, 3}, {}};
    static_assert(sizeof(Push) == 32);
    Buffer values(ctx, {push.params.width * push.params.height * 4,
                        VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_SRC_BIT, MemoryUsage::GpuOnly, "values"});
    Buffer unused(ctx, {256, VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT, MemoryUsage::Upload, "unused"});
    Image image(ctx, {VK_FORMAT_R32_UINT, push.params.width, push.params.height, 1, 1, false, VK_SAMPLE_COUNT_1_BIT,
                      VK_IMAGE_USAGE_STORAGE_BIT, "pattern image"});
    ctx.submitAndWait([&](VkCommandBuffer cmd) {
        imageBarrier(cmd, image, {VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_GENERAL, VK_PIPELINE_STAGE_2_NONE,
                                  VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_NONE, VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT});
        pipeline->bind(cmd);
        Descriptors(*pipeline)
            .buffer(PRISM_PATTERN_BINDING_VALUES, values)
            .image(PRISM_PATTERN_BINDING_IMAGE, image.view(), VK_IMAGE_LAYOUT_GENERAL)
            .buffer(7, unused)
            .push(cmd);
        pipeline->pushConstants(cmd, push);
        vkCmdDispatch(cmd, 2, 1, 1);
    });
    auto fromBuffer = readbackBuffer(ctx, values);
    int mismatches = 0;
    for (uint32_t y = 0; y < push.params.height; ++y)
        for (uint32_t x = 0; x < push.params.width; ++x) {
            uint32_t v;
            std::memcpy(&v, fromBuffer.data() + 4 * (y * push.params.width + x), 4);
            mismatches += v != gpu::patternValue(x, y, push.params.seed);
        }
    EXPECT_EQ(mismatches, 0);
    // A shader whose push constants the caller does not push at all.
    d.binds->pushConstantSize = 0;
    Status refused = checkComputePipeline(ctx, d);
    ASSERT_FALSE(refused);
    EXPECT_EQ(refused.error(), "pattern: declares a push-constant block (12 bytes); the pattern pipeline pushes none");
}

// --- Pipeline cache ---------------------------------------------------------------------------------------------

TEST(PipelineCache, SavedLoadedAndRebuiltWhenCorrupt) {
    const auto dir = test::scratchDir("cache-test");
    ContextOptions o;
    o.validation = true;
    o.cacheDir = dir;
    std::filesystem::path file;
    {
        auto ctx = Context::create(o);
        ASSERT_TRUE(ctx) << ctx.error();
        EXPECT_FALSE((*ctx)->pipelineCacheLoaded());
        ASSERT_TRUE(createComputePipeline(**ctx, shader::embedded("test/pattern.comp"), "pattern"));
        file = (*ctx)->pipelineCacheFile();
    }
    ASSERT_TRUE(std::filesystem::exists(file)) << file;
    // lavapipe in Mesa 22.3 stores only the header (it has no pipeline cache of its own); GPU drivers add data.
    EXPECT_GE(std::filesystem::file_size(file), sizeof(VkPipelineCacheHeaderVersionOne));
    // A run that adds nothing leaves the file as it was, not rewritten (in a read-only cache directory every run
    // had warned that it could not write it).
    const auto inodeOf = [](const std::filesystem::path& f) {
        struct stat st {};
        return ::stat(f.c_str(), &st) == 0 ? st.st_ino : ino_t(0);
    };
    const ino_t written = inodeOf(file);
    {
        auto ctx = Context::create(o);
        ASSERT_TRUE(ctx) << ctx.error();
        EXPECT_TRUE((*ctx)->pipelineCacheLoaded());
    }
    EXPECT_EQ(inodeOf(file), written) << "an unchanged pipeline cache was written again";
    std::ofstream(file, std::ios::binary | std::ios::trunc) << "garbage that is not a pipeline cache header.....";
    std::vector<std::string> warnings;
    auto previous = log::setSink([&](log::Level l, std::string_view m) {
        if (l == log::Level::Warn) warnings.emplace_back(m);
    });
    {
        auto ctx = Context::create(o);
        ASSERT_TRUE(ctx) << ctx.error();
        EXPECT_FALSE((*ctx)->pipelineCacheLoaded());
        EXPECT_TRUE(createComputePipeline(**ctx, shader::embedded("test/pattern.comp"), "pattern"));
    }
    log::setSink(previous);
    ASSERT_EQ(warnings.size(), 1u);
    EXPECT_NE(warnings[0].find("corrupt"), std::string::npos) << warnings[0];
    {
        auto ctx = Context::create(o);  // the corrupt file was replaced by a good one
        ASSERT_TRUE(ctx);
        EXPECT_TRUE((*ctx)->pipelineCacheLoaded());
    }
}

}  // namespace
}  // namespace prism::vk
