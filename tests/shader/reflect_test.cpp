#include "shader/reflect.h"

#include <gtest/gtest.h>

#include "shader/compiler.h"
#include "test_util.h"

namespace prism::shader {
namespace {

using test::contains;
using test::data;
using test::shadersDir;

Reflection reflectFile(const fs::path& path) {
    auto compiled = compileFile(path, {.includeDirs = {shadersDir()}});
    EXPECT_TRUE(compiled) << compiled.error();
    if (!compiled) return {};
    auto r = reflect(compiled->spirv, path.filename().string());
    EXPECT_TRUE(r) << r.error();
    return r ? *r : Reflection{};
}

void expectBinding(const Reflection& r, uint32_t set, uint32_t binding, VkDescriptorType type, uint32_t count,
                   VkShaderStageFlags stages, const char* name, bool runtime = false) {
    SCOPED_TRACE(testing::Message() << "set " << set << " binding " << binding);
    const Binding* b = r.find(set, binding);
    ASSERT_NE(b, nullptr);
    EXPECT_EQ(b->type, type) << descriptorTypeName(b->type);
    EXPECT_EQ(b->count, count);
    EXPECT_EQ(b->runtimeArray, runtime);
    EXPECT_EQ(b->stages, stages);
    EXPECT_EQ(b->name, name);
}

TEST(ShaderReflect, ComputeResources) {
    const Reflection r = reflectFile(data("reflect.comp"));
    EXPECT_EQ(r.source, "reflect.comp");
    EXPECT_EQ(r.stages, VK_SHADER_STAGE_COMPUTE_BIT);
    ASSERT_EQ(r.bindings.size(), 7u);
    const auto C = VK_SHADER_STAGE_COMPUTE_BIT;
    expectBinding(r, 0, 0, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, 1, C, "camera");
    expectBinding(r, 0, 1, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 1, C, "particles");
    expectBinding(r, 1, 0, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, 1, C, "outImage");
    expectBinding(r, 1, 2, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 4, C, "textures");
    expectBinding(r, 2, 3, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 0, C, "bindless", /*runtime=*/true);
    expectBinding(r, 2, 4, VK_DESCRIPTOR_TYPE_SAMPLED_IMAGE, 1, C, "separateTex");
    expectBinding(r, 2, 5, VK_DESCRIPTOR_TYPE_SAMPLER, 1, C, "separateSampler");
    // Sorted by (set, binding).
    for (size_t i = 1; i < r.bindings.size(); ++i)
        EXPECT_LT(std::pair(r.bindings[i - 1].set, r.bindings[i - 1].binding),
                  std::pair(r.bindings[i].set, r.bindings[i].binding));
    EXPECT_EQ(r.setCount(), 3u);
    EXPECT_EQ(r.pushConstants.offset, 0u);
    EXPECT_EQ(r.pushConstants.size, 24u);  // vec4 + uint + uint (std430)
    EXPECT_EQ(r.pushConstants.stages, C);
    EXPECT_EQ(r.localSize, (std::array<uint32_t, 3>{16, 4, 2}));
    EXPECT_TRUE(r.vertexInputs.empty());
}

TEST(ShaderReflect, PatternShaderMatchesSharedHeader) {
    const Reflection r = reflectFile(shadersDir() / "test/pattern.comp");
    ASSERT_EQ(r.bindings.size(), 2u);
    expectBinding(r, 0, 0, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 1, VK_SHADER_STAGE_COMPUTE_BIT, "Out");  // anonymous
    expectBinding(r, 0, 1, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, 1, VK_SHADER_STAGE_COMPUTE_BIT, "img");
    EXPECT_EQ(r.pushConstants.size, 12u);
    EXPECT_EQ(r.localSize, (std::array<uint32_t, 3>{8, 8, 1}));
}

TEST(ShaderReflect, VertexInputs) {
    const Reflection r = reflectFile(data("mesh.vert"));
    ASSERT_EQ(r.vertexInputs.size(), 4u);
    EXPECT_EQ(r.vertexInputs[0].location, 0u);
    EXPECT_EQ(r.vertexInputs[0].format, VK_FORMAT_R32G32B32_SFLOAT);
    EXPECT_EQ(r.vertexInputs[0].name, "position");
    EXPECT_EQ(r.vertexInputs[1].format, VK_FORMAT_R32G32_SFLOAT);
    EXPECT_EQ(r.vertexInputs[2].format, VK_FORMAT_R32G32B32A32_SINT);
    EXPECT_EQ(r.vertexInputs[3].location, 3u);
    EXPECT_EQ(r.vertexInputs[3].format, VK_FORMAT_R32_UINT);
    EXPECT_EQ(r.pushConstants.offset, 0u);
    EXPECT_EQ(r.pushConstants.size, 64u);
    EXPECT_EQ(r.localSize, (std::array<uint32_t, 3>{0, 0, 0}));
}

TEST(ShaderReflect, MergeVertexAndFragment) {
    const Reflection stages[] = {reflectFile(data("mesh.vert")), reflectFile(data("mesh.frag"))};
    EXPECT_EQ(stages[1].pushConstants.offset, 64u);
    EXPECT_EQ(stages[1].pushConstants.size, 16u);
    auto m = merge(stages);
    ASSERT_TRUE(m) << m.error();
    const auto VF = VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT;
    EXPECT_EQ(m->stages, VF);
    EXPECT_EQ(m->source, "mesh.vert+mesh.frag");
    ASSERT_EQ(m->bindings.size(), 2u);
    expectBinding(*m, 0, 0, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, 1, VF, "frame");
    expectBinding(*m, 0, 1, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 1, VK_SHADER_STAGE_FRAGMENT_BIT, "albedo");
    EXPECT_EQ(m->pushConstants.offset, 0u);  // one range over the vertex [0,64) and fragment [64,80) parts
    EXPECT_EQ(m->pushConstants.size, 80u);
    EXPECT_EQ(m->pushConstants.stages, VF);
    EXPECT_EQ(m->vertexInputs.size(), 4u);
}

TEST(ShaderReflect, MergeTrianglePair) {
    const Reflection stages[] = {reflectFile(shadersDir() / "test/triangle.vert"),
                                 reflectFile(shadersDir() / "test/triangle.frag")};
    auto m = merge(stages);
    ASSERT_TRUE(m) << m.error();
    EXPECT_TRUE(m->bindings.empty());
    EXPECT_TRUE(m->vertexInputs.empty());  // positions come from push constants
    EXPECT_EQ(m->pushConstants.offset, 0u);
    EXPECT_EQ(m->pushConstants.size, 64u);
    EXPECT_EQ(m->pushConstants.stages, VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT);
}

TEST(ShaderReflect, MergeConflictNamesBothShaders) {
    const Reflection stages[] = {reflectFile(data("mesh.vert")), reflectFile(data("conflict.frag"))};
    auto m = merge(stages);
    ASSERT_FALSE(m);
    EXPECT_EQ(m.error(),
              "set 0 binding 0: uniform buffer 'frame' in mesh.vert conflicts with combined image sampler 'frame' in "
              "conflict.frag");
}

TEST(ShaderReflect, MergeRejectsTwoOfOneStage) {
    const Reflection stages[] = {reflectFile(data("mesh.vert")), reflectFile(data("mesh.vert"))};
    auto m = merge(stages);
    ASSERT_FALSE(m);
    EXPECT_TRUE(contains(m.error(), "same stage"));
}

Reflection reflectSource(const char* source, const char* name, Stage stage) {
    auto compiled = compileSource(source, name, stage, {.includeDirs = {shadersDir()}});
    EXPECT_TRUE(compiled) << compiled.error();
    if (!compiled) return {};
    auto r = reflect(compiled->spirv, name);
    EXPECT_TRUE(r) << r.error();
    return r ? *r : Reflection{};
}

TEST(ShaderReflect, StageInputsAndOutputs) {
    const Reflection vs = reflectSource(R"(#version 460
layout(location = 0) in vec3 position;
layout(location = 0) out vec3 a;
layout(location = 1) flat out uvec2 b;
layout(location = 2) out mat3 c;
layout(location = 5) out float d[2];
layout(location = 7, component = 1) out vec2 e;
void main() { a = position; b = uvec2(1); c = mat3(1.0); d[0] = d[1] = 0.0; e = vec2(0.0); gl_Position = vec4(0.0); }
)", "io.vert", Stage::Vertex);
    ASSERT_EQ(vs.stageOutputs.size(), 5u);  // gl_Position is a built-in: not listed
    const char* types[] = {"vec3", "uvec2", "mat3", "float[2]", "vec2"};
    const uint32_t locations[] = {0, 1, 2, 5, 7};
    for (size_t i = 0; i < 5; ++i) {
        EXPECT_EQ(vs.stageOutputs[i].type, types[i]);
        EXPECT_EQ(vs.stageOutputs[i].location, locations[i]);
    }
    EXPECT_EQ(vs.stageOutputs[4].component, 1u);
    EXPECT_EQ(vs.stageOutputs[4].name, "e");
    ASSERT_EQ(vs.stageInputs.size(), 1u);
    EXPECT_EQ(vs.stageInputs[0].type, "vec3");
}

TEST(ShaderReflect, MergeChecksTheFragmentInputsAgainstTheVertexOutputs) {
    // The renderer's own pairs match (the forward pass's vertex stage writes a location its fragment stage skips).
    for (const char* fs : {"render/forward.frag", "render/forward_debug.frag", "render/wireframe.frag"}) {
        const Reflection stages[] = {reflectFile(shadersDir() / "render/forward.vert"), reflectFile(shadersDir() / fs)};
        auto m = merge(stages);
        EXPECT_TRUE(m) << m.error();
    }
    for (const char* fs : {"render/composite.frag", "render/composite_sky.frag", "render/composite_hdr_msaa.frag"}) {
        const Reflection stages[] = {reflectFile(shadersDir() / "render/composite.vert"), reflectFile(shadersDir() / fs)};
        auto m = merge(stages);
        EXPECT_TRUE(m) << m.error();
    }
    const char* fsSource = R"(#version 460
layout(location = 0) in vec3 inSky;
layout(location = 0) out vec4 outColor;
void main() { outColor = vec4(inSky, 1.0); }
)";
    const Reflection fs = reflectSource(fsSource, "sky.frag", Stage::Fragment);
    // The tester's edit: the sky ray moved to a location the fragment stage does not read.
    const Reflection moved = reflectSource(R"(#version 460
layout(location = 3) out vec3 outSky;
void main() { outSky = vec3(1.0); gl_Position = vec4(0.0); }
)", "sky.vert", Stage::Vertex);
    const Reflection pair[] = {moved, fs};
    auto m = merge(pair);
    ASSERT_FALSE(m);
    EXPECT_EQ(m.error(), "sky.frag: input location 0 vec3 'inSky' is not an output of sky.vert (its outputs: "
                         "location 3 vec3 'outSky')");
    const Reflection retyped = reflectSource(R"(#version 460
layout(location = 0) out vec4 outSky;
void main() { outSky = vec4(1.0); gl_Position = vec4(0.0); }
)", "sky.vert", Stage::Vertex);
    const Reflection pair2[] = {retyped, fs};
    m = merge(pair2);
    ASSERT_FALSE(m);
    EXPECT_EQ(m.error(), "sky.frag: input location 0 vec3 'inSky' is vec4 'outSky' in sky.vert");
    const Reflection none = reflectSource("#version 460\nvoid main() { gl_Position = vec4(0.0); }\n", "none.vert",
                                          Stage::Vertex);
    const Reflection pair3[] = {none, fs};
    m = merge(pair3);
    ASSERT_FALSE(m);
    EXPECT_TRUE(contains(m.error(), "is not an output of none.vert (its outputs: none)"));
    // An output nothing reads is fine.
    const Reflection extra = reflectSource(R"(#version 460
layout(location = 0) out vec3 outSky;
layout(location = 1) out vec4 unused;
void main() { outSky = vec3(1.0); unused = vec4(0.0); gl_Position = vec4(0.0); }
)", "sky.vert", Stage::Vertex);
    const Reflection pair4[] = {extra, fs};
    m = merge(pair4);
    EXPECT_TRUE(m) << m.error();
}

TEST(ShaderReflect, RejectsGarbage) {
    const std::vector<uint32_t> junk = {1, 2, 3, 4, 5, 6};
    auto r = reflect(junk, "junk.spv");
    ASSERT_FALSE(r);
    EXPECT_TRUE(contains(r.error(), "junk.spv: not a SPIR-V module"));
    auto compiled = compileFile(shadersDir() / "test/pattern.comp", {.includeDirs = {shadersDir()}});
    ASSERT_TRUE(compiled);
    std::vector<uint32_t> truncated(compiled->spirv.begin(), compiled->spirv.begin() + compiled->spirv.size() / 2);
    auto t = reflect(truncated, "truncated.spv");
    ASSERT_FALSE(t);
    EXPECT_TRUE(contains(t.error(), "truncated.spv:"));
}

}  // namespace
}  // namespace prism::shader
