#include "passes/renderer.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

#include "config.h"
#include "core/log.h"
#include "gpu/environment.h"
#include "gpu/gpu_scene.h"
#include "image/pack.h"
#include "passes/lod.h"
#include "passes/pass_helpers.h"
#include "passes/surface_features.h"
#include "shader/embedded.h"
#include "shared/features.h"
#include "shared/material.h"
#include "vk/check.h"
#include "vk/commands.h"
#include "vk/context.h"

namespace prism::passes {
using namespace detail;
namespace {

constexpr VkFormat kDepthFormat = VK_FORMAT_D32_SFLOAT;

// Appends the files of `more` that `files` does not list yet.
void addFiles(std::vector<std::filesystem::path>& files, const std::vector<std::filesystem::path>& more) {
    for (const auto& f : more)
        if (std::find(files.begin(), files.end(), f) == files.end()) files.push_back(f);
}

using Loaded = LoadedShader;

Result<Loaded> spirv(const char* name, const std::filesystem::path& dir, std::vector<std::filesystem::path>& files) {
    auto s = shader::loadShader(name, dir);
    if (!s) return std::move(s).takeError();
    addFiles(files, s->files);
    return Loaded{std::move(s->spirv), s->source.empty() ? std::string(name) : s->source};
}

// What each pipeline's draws bind (set 0, written with vk::Descriptors, and the push constants' bytes): a shader
// from a hot-reload folder is checked against these (vk::PipelineBinds), so that an edit the renderer cannot
// feed is refused with an error rather than drawn. Each must list exactly what the draws write.
using Bind = vk::PipelineBinds::Binding;
constexpr VkDescriptorType kUniform = VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER;
constexpr VkDescriptorType kStorage = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
constexpr VkDescriptorType kTexture = VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER;
constexpr VkDescriptorType kTexels = VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER;
constexpr VkDescriptorType kStorageImage = VK_DESCRIPTOR_TYPE_STORAGE_IMAGE;

vk::PipelineBinds binds(std::vector<Bind> bindings, uint32_t pushConstantSize) {
    return {std::move(bindings), pushConstantSize};
}
std::vector<Bind> operator+(std::vector<Bind> a, const std::vector<Bind>& b) {
    a.insert(a.end(), b.begin(), b.end());
    return a;
}
// Renderer::bindMaterial, then what Renderer::bindSurface adds.
const std::vector<Bind> kFrameBinds = {{gpu::kBindingFrame, kUniform, 1}};
const std::vector<Bind> kMaterialBinds = kFrameBinds + std::vector<Bind>{{gpu::kBindingMaterial, kUniform, 1},
                                                                        {gpu::kBindingMaterialTextures, kTexture,
                                                                         gpu::kMaterialTextureCount}};
const std::vector<Bind> kSurfaceBinds =
    kMaterialBinds + std::vector<Bind>{{gpu::kBindingIrradiance, kTexture, 1},
                                       {gpu::kBindingSpecular, kTexture, 1},
                                       {gpu::kBindingBrdfLut, kTexture, 1},
                                       {gpu::kBindingShadowMap, kTexture, 1}};
// The visibility pass's vertex pulling (render/scene_texels.glsl), the shade pass's and classify's lists.
const std::vector<Bind> kSceneTexelBinds = {{gpu::kBindingVertices, kTexels, 1}, {gpu::kBindingIndices, kTexels, 1}};
const std::vector<Bind> kVisListBinds = {{gpu::kBindingVisIds, kTexture, 1},
                                         {gpu::kBindingVisDraw, kUniform, 1},
                                         {gpu::kBindingVisWork, kStorage, 1}};

vk::PipelineBinds forwardBinds() { return binds(kSurfaceBinds, sizeof(gpu::DrawPush)); }
vk::PipelineBinds wireframeBinds() { return binds(kFrameBinds, sizeof(gpu::DrawPush)); }
vk::PipelineBinds shadowBinds(bool mask) { return binds(mask ? kMaterialBinds : kFrameBinds, sizeof(gpu::DrawPush)); }
vk::PipelineBinds compositeBinds() {
    return binds(kFrameBinds + std::vector<Bind>{{1, kTexture, 1}, {gpu::kBindingSpecular, kTexture, 1}},
                 sizeof(gpu::TonemapPush));
}
vk::PipelineBinds visibilityBinds(bool mask) {
    return binds((mask ? kMaterialBinds : kFrameBinds) + kSceneTexelBinds, sizeof(gpu::DrawPush));
}
vk::PipelineBinds classifyBinds() { return binds(kVisListBinds, sizeof(gpu::VisPush)); }
vk::PipelineBinds shadeBinds() {
    return binds(kSurfaceBinds + kSceneTexelBinds + kVisListBinds +
                     std::vector<Bind>{{gpu::kBindingVisDepth, kTexture, 1}, {gpu::kBindingVisOut, kStorageImage, 1}},
                 sizeof(gpu::VisPush));
}

// A pipeline description with its two stages and their files (for messages) filled in.
vk::GraphicsPipelineDesc stagesDesc(const Loaded& vs, const Loaded& fs) {
    vk::GraphicsPipelineDesc d;
    d.vertex = vs.spirv;
    d.fragment = fs.spirv;
    d.vertexFile = vs.file;
    d.fragmentFile = fs.file;
    return d;
}

// The forward pass's opaque pipeline (opaque and mask draws write depth).
vk::GraphicsPipelineDesc forwardDesc(const Loaded& vs, const Loaded& fs, VkSampleCountFlagBits samples, VkFormat hdr,
                                     const char* name) {
    vk::GraphicsPipelineDesc d = stagesDesc(vs, fs);
    d.binds = forwardBinds();
    d.name = name;
    d.colorFormats = {hdr};
    d.depthFormat = kDepthFormat;
    d.samples = samples;
    d.depthTest = d.depthWrite = true;
    d.dynamicCulling = true;
    d.vertexBindings = gpu::GpuScene::vertexBindings();
    d.vertexAttributes = gpu::GpuScene::vertexAttributes();
    return d;
}

// The forward pass's two pipelines from one fragment shader: opaque and mask draws write depth; blend draws do
// not, and are composited with premultiplied "over". `constants`: the fragment shader's specialization.
Status createForwardPipelines(vk::Context& ctx, const Loaded& vs, const Loaded& fs, VkSampleCountFlagBits samples,
                              VkFormat hdr, const char* opaqueName, const char* blendName,
                              std::vector<uint32_t> constants, vk::Pipeline& opaque, vk::Pipeline& blend) {
    vk::GraphicsPipelineDesc d = forwardDesc(vs, fs, samples, hdr, opaqueName);
    d.fragmentConstants = std::move(constants);
    auto o = vk::createGraphicsPipeline(ctx, d);
    if (!o) return std::move(o).takeError();
    d.name = blendName;
    d.depthWrite = false;
    d.blend = vk::BlendMode::PremultipliedAlpha;
    auto b = vk::createGraphicsPipeline(ctx, d);
    if (!b) return std::move(b).takeError();
    opaque = std::move(*o);
    blend = std::move(*b);
    return {};
}

// The composite pass over the resolved image: into the 8-bit sRGB image (`ldrFormat`), and the scene-linear one
// for EXR (`hdr`, in `hdrFormat`).
// The shade pass of one surface variant (`constants`; none: the generic shader).
vk::ComputePipelineDesc shadeDesc(const Loaded& cs, std::vector<uint32_t> constants) {
    vk::ComputePipelineDesc d;
    d.spirv = cs.spirv;
    d.name = "shade";
    d.file = cs.file;
    d.constants = std::move(constants);
    d.binds = shadeBinds();
    return d;
}

vk::GraphicsPipelineDesc compositeDesc(const Loaded& vs, const Loaded& fs, bool hdr, VkFormat ldrFormat,
                                       VkFormat hdrFormat) {
    vk::GraphicsPipelineDesc d = stagesDesc(vs, fs);
    d.binds = compositeBinds();
    d.name = hdr ? "composite hdr" : "composite";
    d.colorFormats = {ldrFormat};
    if (hdr) d.colorFormats.push_back(hdrFormat);
    return d;
}

// The visibility pass's (opaque or mask draws). No vertex input: render/vis_vertex.glsl pulls the vertices from
// the texel buffers.
vk::GraphicsPipelineDesc visibilityDesc(const Loaded& vs, const Loaded& fs, bool mask, VkSampleCountFlagBits samples) {
    vk::GraphicsPipelineDesc v = stagesDesc(vs, fs);
    v.binds = visibilityBinds(mask);
    v.name = mask ? "visibility mask" : "visibility opaque";
    v.colorFormats = {kVisFormat};
    v.depthFormat = kDepthFormat;
    v.samples = samples;
    v.depthTest = v.depthWrite = true;
    v.dynamicCulling = true;
    return v;
}

vk::ComputePipelineDesc classifyDesc(const Loaded& cs) {
    vk::ComputePipelineDesc c;
    c.spirv = cs.spirv;
    c.name = "classify";
    c.file = cs.file;
    c.binds = classifyBinds();
    return c;
}

// The wireframe overlay over the tone-mapped image (`ldrFormat`).
vk::GraphicsPipelineDesc wireframeDesc(const Loaded& vs, const Loaded& fs, VkFormat ldrFormat) {
    vk::GraphicsPipelineDesc w = stagesDesc(vs, fs);
    w.binds = wireframeBinds();
    w.name = "wireframe";
    w.colorFormats = {ldrFormat};
    w.polygonMode = VK_POLYGON_MODE_LINE;
    w.blend = vk::BlendMode::Alpha;
    w.vertexBindings = gpu::GpuScene::vertexBindings();
    w.vertexAttributes = gpu::GpuScene::vertexAttributes();
    return w;
}

// Making a pipeline variant whose shaders createPipelines (or createVisibilityPipelines) checked cannot fail but
// for a Vulkan error, which VK_CHECK reports.
void checked(const Status& s) {
    if (s) return;
    std::fprintf(stderr, "prism: internal error: a checked pipeline failed: %s\n", s.error().c_str());
    std::abort();
}
vk::Pipeline checked(Result<vk::Pipeline> p) {
    if (!p) checked(Status(Error{p.error()}));
    return std::move(*p);
}

}  // namespace

Result<std::unique_ptr<Renderer>> Renderer::create(vk::Context& ctx, uint32_t width, uint32_t height, uint32_t msaa,
                                                   const std::filesystem::path& shaderDir, HdrTargets targets,
                                                   LdrOrder order) {
    std::unique_ptr<Renderer> r(new Renderer(ctx));
    r->hdrFormat_ = targets == HdrTargets::Float ? VK_FORMAT_R32G32B32A32_SFLOAT : VK_FORMAT_R16G16B16A16_SFLOAT;
    r->ldrFormat_ = order == LdrOrder::Bgra ? VK_FORMAT_B8G8R8A8_SRGB : VK_FORMAT_R8G8B8A8_SRGB;
    PRISM_TRY(r->init(width, height, msaa, shaderDir));
    return r;
}

Renderer::~Renderer() {
    for (VkImageView v : shadowLayerViews_) vkDestroyImageView(ctx_.device(), v, nullptr);
}

Status Renderer::checkSize(uint32_t width, uint32_t height) const {
    const auto& limits = ctx_.properties().limits;
    if (width == 0 || height == 0 || width > limits.maxFramebufferWidth || height > limits.maxFramebufferHeight)
        return fail("image size %ux%u is outside 1..%ux%u", width, height, limits.maxFramebufferWidth,
                    limits.maxFramebufferHeight);
    return {};
}

Status Renderer::init(uint32_t width, uint32_t height, uint32_t msaa, const std::filesystem::path& shaderDir) {
    PRISM_TRY(checkSize(width, height));
    const auto& limits = ctx_.properties().limits;
    if (msaa != 1 && msaa != 2 && msaa != 4 && msaa != 8) return fail("msaa %u: expected 1, 2, 4 or 8", msaa);
    // A count the device lacks (lavapipe has 1 and 4 only) falls back to the largest supported one below it.
    const VkSampleCountFlags supported = limits.framebufferColorSampleCounts & limits.framebufferDepthSampleCounts;
    uint32_t use = msaa;
    while (use > 1 && !(supported & use)) use >>= 1;
    if (use != msaa) PRISM_WARN("msaa %u is not supported by %s: using %u", msaa, ctx_.deviceInfo().name.c_str(), use);
    msaa = use;
    width_ = width;
    height_ = height;
    samples_ = VkSampleCountFlagBits(msaa);

    auto pipelines = createPipelines(shaderDir);
    if (!pipelines) return std::move(pipelines).takeError();
    p_ = std::move(*pipelines);
    shaderFiles_ = p_.files;
    shaderDir_ = shaderDir;
    visSupported_ = visibilitySupported(samples_);

    createTargets();
    vk::SamplerDesc shadowSampler;
    shadowSampler.filter = VK_FILTER_LINEAR;
    shadowSampler.mipmap = VK_SAMPLER_MIPMAP_MODE_NEAREST;
    shadowSampler.compare = true;
    shadowSampler.compareOp = VK_COMPARE_OP_GREATER_OR_EQUAL;
    shadowSampler.name = "shadow compare";
    shadowSampler_ = vk::Sampler(ctx_, shadowSampler);
    vk::SamplerDesc point;
    point.filter = VK_FILTER_NEAREST;
    point.mipmap = VK_SAMPLER_MIPMAP_MODE_NEAREST;
    point.name = "point";
    pointSampler_ = vk::Sampler(ctx_, point);
    for (uint32_t i = 0; i < kSlots; ++i) {
        frameBuffers_[i] = vk::Buffer(ctx_, {sizeof(gpu::Frame), VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT,
                                             vk::MemoryUsage::Upload, "frame"});
        timers_[i] = std::make_unique<vk::GpuTimer>(ctx_);
    }
    ensureShadowLayers(1);
    return {};
}

Result<Renderer::Pipelines> Renderer::createPipelines(const std::filesystem::path& dir) const {
    Pipelines out;
    auto fwdVs = spirv("render/forward.vert", dir, out.files);
    auto fwdFs = spirv("render/forward.frag", dir, out.files);
    auto shVs = spirv("render/shadow.vert", dir, out.files);
    auto shFs = spirv("render/shadow.frag", dir, out.files);
    auto shOpaqueFs = spirv("render/shadow_opaque.frag", dir, out.files);
    auto compVs = spirv("render/composite.vert", dir, out.files);
    for (auto* s : {&fwdVs, &fwdFs, &shVs, &shFs, &shOpaqueFs, &compVs})
        if (!*s) return Error{s->error()};
    // By CompositeInput, then without and with the HDR output.
    const char* compNames[3][2] = {{"render/composite.frag", "render/composite_hdr.frag"},
                                   {"render/composite_msaa.frag", "render/composite_hdr_msaa.frag"},
                                   {"render/composite_sky.frag", "render/composite_hdr_sky.frag"}};
    for (int input = 0; input < 3; ++input)
        for (int hdr = 0; hdr < 2; ++hdr) {
            auto fs = spirv(compNames[input][hdr], dir, out.files);
            if (!fs) return Error{fs.error()};
            PRISM_TRY(vk::checkGraphicsPipeline(ctx_, compositeDesc(*compVs, *fs, hdr == 1, ldrFormat_, hdrFormat_)));
            out.compositeFs[input][hdr] = std::move(*fs);
        }

    // The specialised pipelines come later, per variant; their shaders are checked now.
    PRISM_TRY(vk::checkGraphicsPipeline(ctx_, forwardDesc(*fwdVs, *fwdFs, samples_, hdrFormat_, "forward")));
    out.forwardVs = std::move(*fwdVs);
    out.forwardFs = std::move(*fwdFs);
    out.compositeVs = std::move(*compVs);

    vk::GraphicsPipelineDesc sh;
    sh.vertex = shVs->spirv;
    sh.fragment = shOpaqueFs->spirv;
    sh.vertexFile = shVs->file;
    sh.fragmentFile = shOpaqueFs->file;
    sh.binds = shadowBinds(false);
    sh.name = "shadow opaque";
    sh.depthFormat = kDepthFormat;
    sh.depthTest = sh.depthWrite = true;
    sh.depthBias = true;
    sh.dynamicCulling = true;
    sh.vertexBindings = gpu::GpuScene::vertexBindings();
    sh.vertexAttributes = gpu::GpuScene::vertexAttributes();
    auto shadowOpaque = vk::createGraphicsPipeline(ctx_, sh);
    if (!shadowOpaque) return std::move(shadowOpaque).takeError();
    out.shadowOpaque = std::move(*shadowOpaque);
    sh.fragment = shFs->spirv;
    sh.fragmentFile = shFs->file;
    sh.binds = shadowBinds(true);
    sh.name = "shadow mask";
    auto shadowMask = vk::createGraphicsPipeline(ctx_, sh);
    if (!shadowMask) return std::move(shadowMask).takeError();
    out.shadowMask = std::move(*shadowMask);
    return out;
}

const vk::Pipeline& Renderer::forwardPipeline(uint32_t features, bool blend) {
    auto it = p_.forward.find(features);
    if (it == p_.forward.end()) {
        ForwardPipelines f;
        checked(createForwardPipelines(ctx_, p_.forwardVs, p_.forwardFs, samples_, hdrFormat_, "forward opaque",
                                       "forward blend", {features}, f.opaque, f.blend));
        it = p_.forward.emplace(features, std::move(f)).first;
    }
    return blend ? it->second.blend : it->second.opaque;
}

const vk::Pipeline& Renderer::shadePipeline(uint32_t features) {
    auto it = vis_->shade.find(features);
    if (it != vis_->shade.end()) return it->second;
    return vis_->shade.emplace(features, checked(vk::createComputePipeline(ctx_, shadeDesc(vis_->shadeCs, {features}))))
        .first->second;
}

const vk::Pipeline& Renderer::compositePipeline(CompositeInput input, bool hdr, uint32_t toneMapper,
                                                uint32_t background) {
    const auto key = std::make_tuple(input, hdr, toneMapper, background);
    auto it = p_.composite.find(key);
    if (it != p_.composite.end()) return it->second;
    const Loaded& fs = p_.compositeFs[size_t(input)][hdr ? 1 : 0];
    vk::GraphicsPipelineDesc d = compositeDesc(p_.compositeVs, fs, hdr, ldrFormat_, hdrFormat_);
    d.fragmentConstants = {toneMapper, background, uint32_t(samples_)};
    return p_.composite.emplace(key, checked(vk::createGraphicsPipeline(ctx_, d))).first->second;
}

Result<Renderer::VisibilityShaders> Renderer::loadVisibilityShaders(const std::filesystem::path& dir) const {
    VisibilityShaders out;
    auto visVs = spirv("render/vis.vert", dir, out.files);
    auto visMaskVs = spirv("render/vis_mask.vert", dir, out.files);
    auto visFs = spirv("render/vis.frag", dir, out.files);
    auto visMaskFs = spirv("render/vis_mask.frag", dir, out.files);
    for (auto* s : {&visVs, &visMaskVs, &visFs, &visMaskFs})
        if (!*s) return Error{s->error()};
    PRISM_TRY(vk::checkGraphicsPipeline(ctx_, visibilityDesc(*visVs, *visFs, false, samples_)));
    PRISM_TRY(vk::checkGraphicsPipeline(ctx_, visibilityDesc(*visMaskVs, *visMaskFs, true, samples_)));
    PRISM_TRY(loadShadeShaders(dir, samples_, out.shadeCs, out.classifyCs, out.files));
    out.visVs = std::move(*visVs);
    out.visMaskVs = std::move(*visMaskVs);
    out.visFs = std::move(*visFs);
    out.visMaskFs = std::move(*visMaskFs);
    return out;
}

Status Renderer::loadShadeShaders(const std::filesystem::path& dir, VkSampleCountFlagBits samples, Loaded& shade,
                                  Loaded& classify, std::vector<std::filesystem::path>& files) const {
    const std::string count = std::to_string(uint32_t(samples));
    // The output image's format is in the shader (an imageLoad needs it: lavapipe has no
    // shaderStorageImageReadWithoutFormat), so float targets have shaders of their own.
    const std::string shadeName = "render/shade_" + count + (floatTargets() ? "_f32" : "") + ".comp";
    const std::string classifyName = "render/classify_" + count + ".comp";
    auto shadeCs = spirv(shadeName.c_str(), dir, files);
    if (!shadeCs) return std::move(shadeCs).takeError();
    auto classifyCs = spirv(classifyName.c_str(), dir, files);
    if (!classifyCs) return std::move(classifyCs).takeError();
    PRISM_TRY(vk::checkComputePipeline(ctx_, shadeDesc(*shadeCs, {})));  // its variants come later
    PRISM_TRY(vk::checkComputePipeline(ctx_, classifyDesc(*classifyCs)));
    shade = std::move(*shadeCs);
    classify = std::move(*classifyCs);
    return {};
}

Result<Renderer::VisibilityPipelines> Renderer::createVisibilityPipelines(const VisibilityShaders& sh) const {
    VisibilityPipelines out;
    auto visOpaque = vk::createGraphicsPipeline(ctx_, visibilityDesc(sh.visVs, sh.visFs, false, samples_));
    if (!visOpaque) return std::move(visOpaque).takeError();
    auto visMask = vk::createGraphicsPipeline(ctx_, visibilityDesc(sh.visMaskVs, sh.visMaskFs, true, samples_));
    if (!visMask) return std::move(visMask).takeError();
    auto classify = vk::createComputePipeline(ctx_, classifyDesc(sh.classifyCs));
    if (!classify) return std::move(classify).takeError();
    out.visOpaque = std::move(*visOpaque);
    out.visMask = std::move(*visMask);
    out.shadeCs = sh.shadeCs;
    out.classify = std::move(*classify);
    out.files = sh.files;
    return out;
}

std::string Renderer::ensureVisibilityPipelines() {
    if (vis_) return {};
    // A failure is not tried again (recompiled) every frame: only after the next reload.
    if (!visError_.empty()) return visError_;
    Result<VisibilityShaders> shaders = visShaders_ ? Result<VisibilityShaders>(std::move(*visShaders_))
                                                    : loadVisibilityShaders(shaderDir_);
    visShaders_.reset();
    if (!shaders) return visError_ = shaders.error();
    auto vis = createVisibilityPipelines(*shaders);
    if (!vis) return visError_ = vis.error();
    vis_ = std::make_unique<VisibilityPipelines>(std::move(*vis));
    addFiles(shaderFiles_, vis_->files);
    return {};
}

bool Renderer::visibilitySupported(VkSampleCountFlagBits samples) const {
    const auto& limits = ctx_.properties().limits;
    VkFormatProperties hdr, vis;
    vkGetPhysicalDeviceFormatProperties(ctx_.physicalDevice(), hdrFormat_, &hdr);
    vkGetPhysicalDeviceFormatProperties(ctx_.physicalDevice(), kVisFormat, &vis);
    const auto need = [](VkFormatFeatureFlags have, VkFormatFeatureFlags want) { return (have & want) == want; };
    // shade.glsl assumes the standard sample locations.
    return limits.standardSampleLocations &&
           need(hdr.optimalTilingFeatures, VK_FORMAT_FEATURE_STORAGE_IMAGE_BIT) &&
           need(vis.optimalTilingFeatures, VK_FORMAT_FEATURE_COLOR_ATTACHMENT_BIT | VK_FORMAT_FEATURE_SAMPLED_IMAGE_BIT) &&
           (limits.framebufferColorSampleCounts & samples) && (limits.framebufferDepthSampleCounts & samples) &&
           (limits.sampledImageColorSampleCounts & samples) && (limits.sampledImageDepthSampleCounts & samples);
}

bool Renderer::wireframeSupported() const {
    VkPhysicalDeviceFeatures features;
    vkGetPhysicalDeviceFeatures(ctx_.physicalDevice(), &features);
    return features.fillModeNonSolid == VK_TRUE;
}

Result<Renderer::ExtraShaders> Renderer::loadExtraShaders(const std::filesystem::path& dir) const {
    ExtraShaders out;
    auto fwdVs = spirv("render/forward.vert", dir, out.files);
    auto fwdDebugFs = spirv("render/forward_debug.frag", dir, out.files);
    auto wireFs = spirv("render/wireframe.frag", dir, out.files);
    for (auto* s : {&fwdVs, &fwdDebugFs, &wireFs})
        if (!*s) return Error{s->error()};
    // The blend variant has the opaque one's shaders and bindings: one check is both's.
    PRISM_TRY(vk::checkGraphicsPipeline(ctx_, forwardDesc(*fwdVs, *fwdDebugFs, samples_, hdrFormat_, "forward (debug views)")));
    if (wireframeSupported()) PRISM_TRY(vk::checkGraphicsPipeline(ctx_, wireframeDesc(*fwdVs, *wireFs, ldrFormat_)));
    out.forwardVs = std::move(*fwdVs);
    out.debugFs = std::move(*fwdDebugFs);
    out.wireFs = std::move(*wireFs);
    return out;
}

Result<Renderer::ExtraPipelines> Renderer::createExtraPipelines(const ExtraShaders& sh) const {
    ExtraPipelines out;
    PRISM_TRY(createForwardPipelines(ctx_, sh.forwardVs, sh.debugFs, samples_, hdrFormat_, "forward opaque (debug views)",
                                     "forward blend (debug views)", {}, out.opaqueDebug, out.blendDebug));
    if (wireframeSupported()) {
        auto wire = vk::createGraphicsPipeline(ctx_, wireframeDesc(sh.forwardVs, sh.wireFs, ldrFormat_));
        if (!wire) return std::move(wire).takeError();
        out.wireframe = std::move(*wire);
    }
    out.files = sh.files;
    return out;
}

std::string Renderer::ensureExtraPipelines() {
    if (extras_) return {};
    // A failure is not tried again (recompiled) every frame: only after the next reload.
    if (!extrasError_.empty()) return extrasError_;
    Result<ExtraShaders> shaders =
        extraShaders_ ? Result<ExtraShaders>(std::move(*extraShaders_)) : loadExtraShaders(shaderDir_);
    extraShaders_.reset();
    if (!shaders) return extrasError_ = shaders.error();
    auto extras = createExtraPipelines(*shaders);
    if (!extras) return extrasError_ = extras.error();
    extras_ = std::make_unique<ExtraPipelines>(std::move(*extras));
    addFiles(shaderFiles_, extras_->files);
    return {};
}

void Renderer::createTargets() {
    const VkImageUsageFlags attach = VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT;
    color_ = {};
    if (samples_ != VK_SAMPLE_COUNT_1_BIT)
        color_ = vk::Image(ctx_, {hdrFormat_, width_, height_, 1, 1, false, samples_,
                                  attach | VK_IMAGE_USAGE_SAMPLED_BIT, "msaa colour"});
    const bool vis = visSupported_;  // the images the shade pass reads and writes need these usages
    depth_ = vk::Image(ctx_, {kDepthFormat, width_, height_, 1, 1, false, samples_,
                              VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT |
                                  (vis ? VkImageUsageFlags(VK_IMAGE_USAGE_SAMPLED_BIT) : 0u),
                              "depth"});
    visIds_ = {};  // made by the first frame that takes the visibility path
    const VkImageUsageFlags shadeOut =
        vis ? VkImageUsageFlags(VK_IMAGE_USAGE_STORAGE_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT) : 0u;
    resolved_ = vk::Image(ctx_, {hdrFormat_, width_, height_, 1, 1, false, VK_SAMPLE_COUNT_1_BIT,
                                 attach | VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT | shadeOut,
                                 "hdr"});
    // TRANSFER_DST: the window repeats a smaller frame's edge texels past it before scaling it up.
    ldr_ = vk::Image(ctx_, {ldrFormat_, width_, height_, 1, 1, false, VK_SAMPLE_COUNT_1_BIT,
                            attach | VK_IMAGE_USAGE_TRANSFER_SRC_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT, "ldr"});
    hdrOut_ = {};
}

Status Renderer::resize(uint32_t width, uint32_t height) {
    PRISM_TRY(checkSize(width, height));
    if (width == width_ && height == height_) return {};
    const uint32_t oldWidth = width_, oldHeight = height_;
    width_ = width;
    height_ = height;
    try {
        createTargets();
    } catch (const vk::OutOfMemory& e) {
        // Targets the device cannot hold (a window dragged huge): the old size again, which it held, so that the
        // caller can go on with it.
        width_ = oldWidth;
        height_ = oldHeight;
        createTargets();
        return fail("%ux%u: %s; keeping %ux%u", width, height, e.what(), oldWidth, oldHeight);
    }
    return {};
}

Status Renderer::reloadShaders(const std::filesystem::path& shaderDir) {
    auto pipelines = createPipelines(shaderDir);
    if (!pipelines) return std::move(pipelines).takeError();
    // Every other shader this renderer may use is compiled and checked too, so that a broken one is this
    // reload's error rather than a view that later shows the plain image: the debug views' and the wireframe's,
    // the visibility path's, and the shade and classify shaders of the other sample counts (an MSAA change makes
    // a renderer of its own from the same folder). Their pipelines are remade now only where they were in use
    // (made on first use); the others are made from the shaders checked here when first needed.
    std::vector<std::filesystem::path> files = pipelines->files;
    auto extraShaders = loadExtraShaders(shaderDir);
    if (!extraShaders) return std::move(extraShaders).takeError();
    addFiles(files, extraShaders->files);
    std::optional<VisibilityShaders> visShaders;
    if (visSupported_) {
        auto v = loadVisibilityShaders(shaderDir);
        if (!v) return std::move(v).takeError();
        addFiles(files, v->files);
        visShaders = std::move(*v);
    }
    for (VkSampleCountFlagBits other : {VK_SAMPLE_COUNT_1_BIT, VK_SAMPLE_COUNT_2_BIT, VK_SAMPLE_COUNT_4_BIT,
                                        VK_SAMPLE_COUNT_8_BIT})
        if (other != samples_ && visibilitySupported(other)) {
            Loaded shade, classify;
            PRISM_TRY(loadShadeShaders(shaderDir, other, shade, classify, files));
        }
    std::unique_ptr<ExtraPipelines> extras;
    if (extras_) {
        auto e = createExtraPipelines(*extraShaders);
        if (!e) return std::move(e).takeError();
        extras = std::make_unique<ExtraPipelines>(std::move(*e));
    }
    std::unique_ptr<VisibilityPipelines> vis;
    if (vis_ && visShaders) {
        auto v = createVisibilityPipelines(*visShaders);
        if (!v) return std::move(v).takeError();
        vis = std::make_unique<VisibilityPipelines>(std::move(*v));
    }
    shadowKey_ = {};  // the shadow shaders may have changed
    p_ = std::move(*pipelines);
    extras_ = std::move(extras);
    vis_ = std::move(vis);
    extraShaders_.reset();
    visShaders_.reset();
    if (!extras_) extraShaders_ = std::move(*extraShaders);
    if (!vis_) visShaders_ = std::move(visShaders);
    extrasError_.clear();
    visError_.clear();
    shaderDir_ = shaderDir;
    shaderFiles_ = std::move(files);
    return {};
}

std::vector<vk::PassTime> Renderer::passTimes(uint32_t slot) { return timers_[slot % kSlots]->results(); }

image::Image Renderer::readLdr() {
    std::vector<uint8_t> bytes = vk::readbackImage(ctx_, ldr_, 0, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL);
    image::Image out(width_, height_, 4);
    for (size_t i = 0; i < bytes.size() && i < out.pixels.size(); ++i) out.pixels[i] = float(bytes[i]) / 255.0f;
    if (ldrFormat_ == VK_FORMAT_B8G8R8A8_SRGB)
        for (size_t i = 0; i + 3 < out.pixels.size(); i += 4) std::swap(out.pixels[i], out.pixels[i + 2]);
    return out;
}

void Renderer::ensureShadowLayers(uint32_t layers) {
    layers = std::max(layers, 1u);
    if (shadowMap_ && shadowMap_.desc().layers >= layers) return;
    // A frame in flight may still sample the old array (window mode: more casters switched on).
    if (shadowMap_) VK_CHECK(vkDeviceWaitIdle(ctx_.device()));
    shadowKey_ = {};
    for (VkImageView v : shadowLayerViews_) vkDestroyImageView(ctx_.device(), v, nullptr);
    shadowLayerViews_.clear();
    const uint32_t size = config::kShadowMapSize;
    vk::ImageDesc desc{kDepthFormat, size, size, 1, layers, false, VK_SAMPLE_COUNT_1_BIT,
                       VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT | VK_IMAGE_USAGE_SAMPLED_BIT |
                           VK_IMAGE_USAGE_TRANSFER_DST_BIT,
                       "shadow maps"};
    desc.array = true;
    shadowMap_ = vk::Image(ctx_, desc);
    for (uint32_t l = 0; l < layers; ++l) {
        VkImageViewCreateInfo v{VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO};
        v.image = shadowMap_.handle();
        v.viewType = VK_IMAGE_VIEW_TYPE_2D;
        v.format = kDepthFormat;
        v.subresourceRange = {VK_IMAGE_ASPECT_DEPTH_BIT, 0, 1, l, 1};
        VkImageView view;
        VK_CHECK(vkCreateImageView(ctx_.device(), &v, nullptr, &view));
        shadowLayerViews_.push_back(view);
    }
    // Never-rendered layers must still be in the sampled layout (a scene without casters binds the array).
    ctx_.submitAndWait([&](VkCommandBuffer cmd) {
        vk::imageBarrier(cmd, shadowMap_,
                         {VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, VK_PIPELINE_STAGE_2_NONE,
                          VK_PIPELINE_STAGE_2_CLEAR_BIT, VK_ACCESS_2_NONE, VK_ACCESS_2_TRANSFER_WRITE_BIT});
        VkClearDepthStencilValue zero{0.0f, 0};
        VkImageSubresourceRange range = shadowMap_.allRange();
        vkCmdClearDepthStencilImage(cmd, shadowMap_.handle(), VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, &zero, 1, &range);
        vk::imageBarrier(cmd, shadowMap_,
                         {VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL,
                          VK_PIPELINE_STAGE_2_CLEAR_BIT, kShadowReaders,
                          VK_ACCESS_2_TRANSFER_WRITE_BIT, VK_ACCESS_2_SHADER_SAMPLED_READ_BIT});
    });
}

Result<RenderOutput> Renderer::render(const scene::Scene& scene, const gpu::GpuScene& gs,
                                      const gpu::GpuEnvironment& env, const RenderOptions& options) {
    RenderOutput out;
    FrameStats stats;
    ctx_.submitAndWait([&](VkCommandBuffer cmd) { stats = record(cmd, 0, scene, gs, env, options); });
    if (!stats.pipelineError.empty()) return Error{stats.pipelineError};
    out.drawCalls = stats.drawCalls;
    out.shadowsRendered = stats.shadowsRendered;
    out.visibility = stats.visibility;
    out.triangles = stats.triangles;
    out.warnings = std::move(stats.warnings);
    out.passes = passTimes(0);
    for (const auto& p : out.passes) out.gpuMs += p.ms;
    if (options.readLdr) out.ldr = readLdr();
    if (options.readHdr) {
        std::vector<uint8_t> bytes = vk::readbackImage(ctx_, hdrOut_, 0, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL);
        out.hdr = image::Image(width_, height_, 4);
        if (floatTargets()) {
            std::memcpy(out.hdr.pixels.data(), bytes.data(), std::min(bytes.size(), out.hdr.pixels.size() * sizeof(float)));
        } else {
            const auto* half = reinterpret_cast<const uint16_t*>(bytes.data());
            for (size_t i = 0; i < out.hdr.pixels.size(); ++i) out.hdr.pixels[i] = image::halfToFloat(half[i]);
        }
    }
    return out;
}

void Renderer::bindMaterial(vk::Descriptors& ds, uint32_t slot, const gpu::GpuScene& gs, const gpu::DrawItem& d) const {
    ds.buffer(gpu::kBindingFrame, frameBuffers_[slot]);
    ds.buffer(gpu::kBindingMaterial, gs.materialBuffer(), VkDeviceSize(d.material) * gs.materialStride(),
              sizeof(gpu::Material));
    ds.images(gpu::kBindingMaterialTextures, gs.materialTextures(d.material));
}

void Renderer::bindSurface(vk::Descriptors& ds, uint32_t slot, const gpu::GpuScene& gs, const gpu::GpuEnvironment& env,
                           const gpu::DrawItem& d) const {
    bindMaterial(ds, slot, gs, d);
    ds.image(gpu::kBindingIrradiance, env.irradiance.view(), VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL,
             env.cubeSampler.handle());
    ds.image(gpu::kBindingSpecular, env.specular.view(), VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL,
             env.cubeSampler.handle());
    ds.image(gpu::kBindingBrdfLut, env.brdfLut.view(), VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL,
             env.lutSampler.handle());
    ds.image(gpu::kBindingShadowMap, shadowMap_.view(), VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL,
             shadowSampler_.handle());
}

Renderer::ShadowKey Renderer::shadowKeyOf(const gpu::GpuScene& gs, const FrameData& fd,
                                          std::span<const gpu::DrawItem> draws) {
    ShadowKey key{gs.id(), {}, {}, fd.shadows.empty() ? 0u : fd.shadows.front().texels};
    for (const ShadowCaster& c : fd.shadows) key.viewProj.push_back(c.viewProj);
    for (const gpu::DrawItem& d : draws) key.firstIndex.push_back(d.firstIndex);
    return key;
}

FrameStats Renderer::record(VkCommandBuffer cmd, uint32_t slot, const scene::Scene& scene, const gpu::GpuScene& gs,
                            const gpu::GpuEnvironment& env, const RenderOptions& options) {
    slot %= kSlots;
    FrameStats out;
    // The frame's size: the targets', or the smaller extent asked for (the window's dynamic resolution).
    frame_ = {options.extent.width > 0 ? std::min(options.extent.width, width_) : width_,
              options.extent.height > 0 ? std::min(options.extent.height, height_) : height_};
    const uint32_t w = frame_.width, h = frame_.height;
    const vk::Buffer& frameUbo = frameBuffers_[slot];
    vk::GpuTimer& timer = *timers_[slot];
    EnvironmentInfo envInfo;
    envInfo.present = true;
    envInfo.roughness = env.roughness;
    envInfo.sh9 = env.sh9;
    envInfo.radianceScale = env.radianceScale;
    envInfo.useSh = scene.environment.irradiance == scene::IrradianceSource::Sh9;
    FrameOptions fo;
    fo.width = w;
    fo.height = h;
    fo.aspect = float(width_) / float(height_);
    fo.shadowMapSize = config::kShadowMapSize;
    // A smaller frame (dynamic resolution) renders its shadow maps at its scale too, where it must render them.
    if (w != width_)
        fo.shadowTexels = std::max(1u, uint32_t(std::lround(double(config::kShadowMapSize) * w / width_)));
    fo.debugView = options.debugView;
    fo.maxRadiance = floatTargets() ? std::numeric_limits<float>::max() : 65504.0f;
    FrameData fd = buildFrame(scene, envInfo, fo);
    // The frame's draws, each at the level of detail its size in this view asks for. The shadow pass draws the
    // same levels: a caster's surface then matches the one its shadow falls on (no acne where they differ).
    std::vector<gpu::DrawItem> draws;
    draws.reserve(gs.draws().size());
    for (const gpu::DrawItem& d : gs.draws()) draws.push_back(withLevelFor(d, fd.frame.viewProj, w, h, options.moving));
    ShadowKey shadowKey = shadowKeyOf(gs, fd, draws);
    // Kept maps of more texels than this smaller frame's hold its shadows when only the scale differs (a moving
    // window view asks for another scale every frame, which had re-rendered the maps every frame): the frame
    // samples those, sharper and no dearer, instead of rendering its own. A full-size frame only takes full-size
    // maps, so that it stays the headless render.
    if (options.cacheShadows && fo.shadowTexels > 0 && shadowKey_.texels > fo.shadowTexels && !fd.shadows.empty()) {
        FrameOptions kept = fo;
        kept.shadowTexels = shadowKey_.texels;
        FrameData keptFrame = buildFrame(scene, envInfo, kept);
        if (ShadowKey keptKey = shadowKeyOf(gs, keptFrame, draws); keptKey == shadowKey_) {
            fd = std::move(keptFrame);
            shadowKey = std::move(keptKey);
        }
    }
    out.warnings = fd.warnings;
    // Debug views and the wireframe use pipelines made on their first frame; if those fail to compile (a
    // hot-reload folder with a broken shader), the frame is the plain image, with a warning.
    bool debug = options.debugView != gpu::kDebugNone;
    bool wireframe = options.wireframe;
    if (debug || wireframe)
        if (std::string e = ensureExtraPipelines(); !e.empty()) {
            out.unavailable.push_back("debug views and wireframe unavailable: " + e);
            out.pipelineError = e;
            debug = wireframe = false;
        }
    if (wireframe && !extras_->wireframe) wireframe = false;  // no fillModeNonSolid
    fd.frame.counts.y = debug ? options.debugView : gpu::kDebugNone;
    // A data view (a material input, a normal, depth, the shadow visibility) shows its values as they are:
    // no exposure and no tone curve, which had made a base-colour view under ACES at +2 EV no base colour. The
    // ibl-only and direct-only views are images of light, exposed and tone-mapped as the image is.
    const bool dataView = debug && options.debugView != gpu::kDebugIblOnly && options.debugView != gpu::kDebugDirectOnly;
    if (dataView) fd.frame.exposure.x = 1.0f;
    ensureShadowLayers(uint32_t(fd.shadows.size()));
    std::memcpy(frameUbo.mapped(), &fd.frame, sizeof(gpu::Frame));

    const bool renderShadows = !fd.shadows.empty() && (!options.cacheShadows || shadowKey != shadowKey_);
    out.shadowMaps = uint32_t(fd.shadows.size());

    // Draw order: opaque, then mask (front to back would help early-z; the order inside a class is the
    // model's), then blend back to front by the distance of each draw's bounds centre from the eye.
    // Each draw's screen rectangle (its world box projected, conservatively). A draw with an empty one lies
    // outside the image or wholly behind the eye: the camera's passes leave it out (the shadow pass keeps every
    // caster, since one outside the view may shadow what is in it).
    std::vector<VkRect2D> onScreen(draws.size());
    for (uint32_t i = 0; i < draws.size(); ++i)
        onScreen[i] = screenRect(draws[i].worldBounds, fd.frame.viewProj, w, h);
    std::vector<uint32_t> opaque, blend;
    for (uint32_t i = 0; i < draws.size(); ++i)
        if (onScreen[i].extent.width > 0 && onScreen[i].extent.height > 0)
            (draws[i].alphaMode == scene::AlphaMode::Blend ? blend : opaque).push_back(i);
    std::stable_sort(opaque.begin(), opaque.end(), [&](uint32_t a, uint32_t b) {
        return draws[a].alphaMode < draws[b].alphaMode;
    });
    const glm::vec3 eye(fd.frame.cameraPos);
    const glm::vec3 fwd(fd.frame.cameraDir);
    auto depthOf = [&](uint32_t i) { return glm::dot(draws[i].worldBounds.center() - eye, fwd); };
    std::stable_sort(blend.begin(), blend.end(), [&](uint32_t a, uint32_t b) { return depthOf(a) > depthOf(b); });

    if (options.readHdr && !hdrOut_)
        hdrOut_ = vk::Image(ctx_, {hdrFormat_, width_, height_, 1, 1, false, VK_SAMPLE_COUNT_1_BIT,
                                   VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT, "hdr out"});

    auto materialDescriptors = [&](vk::Descriptors& ds, const gpu::DrawItem& d) {
        bindMaterial(ds, slot, gs, d);
    };
    auto pushForwardDraw = [&](const vk::Pipeline& p, const gpu::DrawItem& d) {
        vk::Descriptors ds(p);
        bindSurface(ds, slot, gs, env, d);
        ds.push(cmd);
    };

    timer.reset(cmd);
    // --- shadow maps (kept from an earlier frame when their key is unchanged) ---
    if (renderShadows) {
        shadowKey_ = std::move(shadowKey);
        out.shadowsRendered = true;
        timer.begin(cmd, "shadow");
        const uint32_t size = config::kShadowMapSize;
        vk::imageBarrier(cmd, shadowMap_,
                         {VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_DEPTH_STENCIL_ATTACHMENT_OPTIMAL,
                          kPreviousFrame,
                          VK_PIPELINE_STAGE_2_EARLY_FRAGMENT_TESTS_BIT | VK_PIPELINE_STAGE_2_LATE_FRAGMENT_TESTS_BIT,
                          kPreviousWrites, VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT |
                                                VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_READ_BIT});
        for (uint32_t layer = 0; layer < fd.shadows.size(); ++layer) {
            const VkRenderingAttachmentInfo da =
                depthAttachment(shadowLayerViews_[layer], VK_ATTACHMENT_STORE_OP_STORE);
            // Only the layer's square that holds the map is cleared and drawn (FrameOptions::shadowTexels).
            const uint32_t texels = fd.shadows[layer].texels;
            const VkRenderingInfo ri = renderingInfo(texels, texels, {}, &da);
            vkCmdBeginRendering(cmd, &ri);
            setViewport(cmd, size, size);
            vkCmdSetScissor(cmd, 0, 1, &ri.renderArea);
            vkCmdSetDepthBias(cmd, config::kShadowBiasConstant, 0.0f, config::kShadowBiasSlope);
            // No culling in the light's view: single-sided and double-sided casters alike shadow from both
            // sides, and closed meshes shadow themselves.
            vkCmdSetCullMode(cmd, VK_CULL_MODE_NONE);
            vkCmdSetFrontFace(cmd, VK_FRONT_FACE_COUNTER_CLOCKWISE);
            bindGeometry(cmd, gs);
            for (scene::AlphaMode mode : {scene::AlphaMode::Opaque, scene::AlphaMode::Mask}) {
                const vk::Pipeline& p = mode == scene::AlphaMode::Opaque ? p_.shadowOpaque : p_.shadowMask;
                bool bound = false;
                for (const gpu::DrawItem& d : draws) {
                    if (d.alphaMode != mode) continue;  // BLEND casts no shadow
                    if (!bound) p.bind(cmd), bound = true;
                    vk::Descriptors ds(p);
                    if (mode == scene::AlphaMode::Mask) materialDescriptors(ds, d);
                    else ds.buffer(gpu::kBindingFrame, frameUbo);
                    ds.push(cmd);
                    gpu::DrawPush push = drawPush(d);
                    push.shadowLayer = layer;
                    p.pushConstants(cmd, push);
                    vkCmdDrawIndexed(cmd, d.indexCount, 1, d.firstIndex, d.vertexOffset, 0);
                }
            }
            vkCmdEndRendering(cmd);
        }
        vk::imageBarrier(cmd, shadowMap_,
                         {VK_IMAGE_LAYOUT_DEPTH_STENCIL_ATTACHMENT_OPTIMAL, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL,
                          VK_PIPELINE_STAGE_2_LATE_FRAGMENT_TESTS_BIT, kShadowReaders,
                          VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT, VK_ACCESS_2_SHADER_SAMPLED_READ_BIT});
        timer.end(cmd);
    }

    // --- the resolved image: the visibility path, or the forward pass ---
    uint64_t visTriangles = 0;
    for (uint32_t i : opaque) visTriangles += draws[i].indexCount / 3;
    // Which path is faster depends on the triangles per covered pixel and on the materials (config.h's path
    // costs); the draws' screen rectangles bound the covered pixels.
    std::vector<VkRect2D> visRects;
    for (uint32_t i : opaque) visRects.push_back(onScreen[i]);
    // What any draw can cover. Outside it the image holds the clear (transparent black), which the composite
    // does not read: only the background goes there. The forward pass clears and draws inside it alone.
    std::vector<VkRect2D> drawnRects = visRects;
    for (uint32_t i : blend) drawnRects.push_back(onScreen[i]);
    const VkRect2D drawn = boundingRect(drawnRects);
    const bool visAllowed =
        visSupported_ && gs.hasTexelViews() && !debug && blend.empty() && visTriangles <= kMaxVisTriangles;
    PathCosts costs;
    for (size_t k = 0; k < opaque.size(); ++k) {
        const gpu::DrawItem& d = draws[opaque[k]];
        const bool textured = (gs.materialRecords()[d.material].flags.z & gpu::kFeatureTextures) != 0u;
        costs.add(visRects[k], d.indexCount / 3, textured);
    }
    bool useVis = visAllowed && (options.path == ShadingPath::Visibility ||
                                 (options.path == ShadingPath::Auto && costs.visibility < costs.forward));
    // Its pipelines are made on the first frame that takes it; if they fail to compile (a hot-reload folder with
    // a broken shader), the frame takes the forward path, with a warning.
    if (useVis)
        if (std::string e = ensureVisibilityPipelines(); !e.empty()) {
            out.unavailable.push_back("visibility path unavailable: " + e);
            out.pipelineError = e;
            useVis = false;
        }
    out.visibility = useVis;
    // Each draw's surface variant: its pipeline compiles out what neither it nor the frame uses.
    const std::vector<uint32_t> features =
        options.specialize
            ? featureKeys(draws, gs.materialRecords(), frameFeatures(fd.frame), config::kMaxSurfaceVariants)
            : std::vector<uint32_t>(draws.size(), gpu::kFeatureAll);
    const VkPipelineStageFlags2 attachStages = VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT;
    if (useVis) {
        recordVisibility(cmd, slot, gs, env, draws, opaque, visRects, features, out);
    } else {
        // --- main pass: opaque + mask, then blend (the background and the MSAA resolve are the composite's) ---
        const bool msaa = samples_ != VK_SAMPLE_COUNT_1_BIT;
        // With MSAA the composite reads the samples and averages them itself (render/composite.glsl): no resolve.
        vk::imageBarrier(cmd, msaa ? color_ : resolved_,
                         {VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL,
                          kPreviousFrame, attachStages, kPreviousWrites, VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT});
        vk::imageBarrier(cmd, depth_,
                         {VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_DEPTH_STENCIL_ATTACHMENT_OPTIMAL,
                          kPreviousFrame,
                          VK_PIPELINE_STAGE_2_EARLY_FRAGMENT_TESTS_BIT | VK_PIPELINE_STAGE_2_LATE_FRAGMENT_TESTS_BIT,
                          kPreviousWrites, VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT |
                                                VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_READ_BIT});
        VkRenderingAttachmentInfo ca{VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO};
        ca.imageView = msaa ? color_.view() : resolved_.view();
        ca.imageLayout = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL;
        ca.loadOp = VK_ATTACHMENT_LOAD_OP_CLEAR;
        ca.storeOp = VK_ATTACHMENT_STORE_OP_STORE;
        ca.clearValue.color = {{0.0f, 0.0f, 0.0f, 0.0f}};  // the background is composited later
        const VkRenderingAttachmentInfo da = depthAttachment(depth_.view(), VK_ATTACHMENT_STORE_OP_DONT_CARE);
        VkRenderingInfo ri = renderingInfo(w, h, {&ca, 1}, &da);
        ri.renderArea = renderAreaOver(drawnRects);

        timer.begin(cmd, "forward");
        vkCmdBeginRendering(cmd, &ri);
        setViewport(cmd, w, h);
        vkCmdSetScissor(cmd, 0, 1, &ri.renderArea);
        bindGeometry(cmd, gs);
        auto drawList = [&](bool blended, const std::vector<uint32_t>& list) {
            const vk::Pipeline* bound = nullptr;
            for (uint32_t i : list) {
                const gpu::DrawItem& d = draws[i];
                const vk::Pipeline& p = debug ? (blended ? extras_->blendDebug : extras_->opaqueDebug)
                                              : forwardPipeline(features[i], blended);
                if (bound != &p) p.bind(cmd), bound = &p;
                setCulling(cmd, d);
                pushForwardDraw(p, d);
                p.pushConstants(cmd, drawPush(d));
                vkCmdDrawIndexed(cmd, d.indexCount, 1, d.firstIndex, d.vertexOffset, 0);
                ++out.drawCalls;
                out.triangles += d.indexCount / 3;
            }
        };
        drawList(false, opaque);
        drawList(true, blend);
        vkCmdEndRendering(cmd);
        timer.end(cmd);
    }

    // --- composite + tone map ---
    timer.begin(cmd, "composite");
    // What it reads: the visibility path's resolved image, or the forward pass's (MSAA) colour.
    const bool readMsaa = !useVis && samples_ != VK_SAMPLE_COUNT_1_BIT;
    const vk::Image& radiance = readMsaa ? color_ : resolved_;
    if (useVis)
        vk::imageBarrier(cmd, resolved_,
                         {VK_IMAGE_LAYOUT_GENERAL, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL,
                          VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT,
                          VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT, VK_ACCESS_2_SHADER_SAMPLED_READ_BIT});
    else
        vk::imageBarrier(cmd, radiance,
                         {VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL,
                          attachStages, VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT,
                          VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT, VK_ACCESS_2_SHADER_SAMPLED_READ_BIT});
    const bool hdrOut = options.readHdr;
    std::vector<const vk::Image*> targets = {&ldr_};
    if (hdrOut) targets.push_back(&hdrOut_);
    std::vector<VkRenderingAttachmentInfo> outs;
    for (const vk::Image* t : targets) {
        vk::imageBarrier(cmd, *t,
                         {VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL,
                          kPreviousFrame, attachStages, kPreviousWrites, VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT});
        VkRenderingAttachmentInfo a{VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO};
        a.imageView = t->view();
        a.imageLayout = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL;
        a.loadOp = VK_ATTACHMENT_LOAD_OP_DONT_CARE;  // every pixel is written
        a.storeOp = VK_ATTACHMENT_STORE_OP_STORE;
        outs.push_back(a);
    }
    const VkRenderingInfo ci = renderingInfo(w, h, outs, nullptr);
    vkCmdBeginRendering(cmd, &ci);
    gpu::TonemapPush tp{};
    tp.mapper = debug && options.debugView == gpu::kDebugDepth ? gpu::kCompositeDepthView
                : uint32_t(dataView ? scene::ToneMapper::None : scene.render.tonemap);
    const uint32_t fromUniforms = ~0u;  // the composite shader's unspecialised value
    // The full-screen triangle, drawn once per scissor rectangle.
    auto composite = [&](CompositeInput input, std::span<const VkRect2D> rects) {
        const vk::Pipeline& cp = options.specialize
                                     ? compositePipeline(input, hdrOut, tp.mapper, fd.frame.counts.w)
                                     : compositePipeline(input, hdrOut, fromUniforms, fromUniforms);
        cp.bind(cmd);
        setViewport(cmd, w, h);
        vk::Descriptors cds(cp);
        cds.buffer(gpu::kBindingFrame, frameUbo);
        cds.image(1, radiance.view(), VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL, pointSampler_.handle());
        cds.image(gpu::kBindingSpecular, env.specular.view(), VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL,
                  env.cubeSampler.handle());
        cds.push(cmd);
        cp.pushConstants(cmd, tp);
        for (const VkRect2D& r : rects) {
            vkCmdSetScissor(cmd, 0, 1, &r);
            vkCmdDraw(cmd, 3, 1, 0, 0);
        }
    };
    // Outside the draws' rectangles the image holds no geometry (the forward pass did not even clear there): the
    // background alone goes there, without reading it.
    if (drawn.extent.width > 0)
        composite(readMsaa ? CompositeInput::Msaa : CompositeInput::Resolved, std::span(&drawn, 1));
    composite(CompositeInput::None, bandsAround(drawn, w, h));
    vkCmdEndRendering(cmd);
    if (wireframe) {
        vk::imageBarrier(cmd, ldr_,
                         {VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL,
                          attachStages, attachStages, VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT,
                          VK_ACCESS_2_COLOR_ATTACHMENT_READ_BIT | VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT});
        VkRenderingAttachmentInfo wa = outs[0];
        wa.loadOp = VK_ATTACHMENT_LOAD_OP_LOAD;
        const VkRenderingInfo wi = renderingInfo(w, h, {&wa, 1}, nullptr);
        vkCmdBeginRendering(cmd, &wi);
        extras_->wireframe.bind(cmd);
        setViewport(cmd, w, h);
        bindGeometry(cmd, gs);
        // The draws in view, as the camera's passes drew them (their levels of detail: the overlay shows them).
        for (const std::vector<uint32_t>* list : {&opaque, &blend})
            for (uint32_t i : *list) {
                const gpu::DrawItem& d = draws[i];
                vk::Descriptors ds(extras_->wireframe);
                ds.buffer(gpu::kBindingFrame, frameUbo);
                ds.push(cmd);
                extras_->wireframe.pushConstants(cmd, drawPush(d));
                vkCmdDrawIndexed(cmd, d.indexCount, 1, d.firstIndex, d.vertexOffset, 0);
                ++out.drawCalls;
            }
        vkCmdEndRendering(cmd);
    }
    for (const vk::Image* t : targets)
        vk::imageBarrier(cmd, *t,
                         {VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL,
                          attachStages, VK_PIPELINE_STAGE_2_TRANSFER_BIT,
                          VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT, VK_ACCESS_2_TRANSFER_READ_BIT});
    timer.end(cmd);
    return out;
}


}  // namespace prism::passes
