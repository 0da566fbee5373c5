#include "passes/renderer.h"

#include <algorithm>
#include <cstring>

#include "config.h"
#include "core/log.h"
#include "gpu/environment.h"
#include "gpu/gpu_scene.h"
#include "image/pack.h"
#include "shader/embedded.h"
#include "shared/material.h"
#include "vk/check.h"
#include "vk/commands.h"
#include "vk/context.h"

namespace prism::passes {
namespace {

constexpr VkFormat kHdrFormat = VK_FORMAT_R16G16B16A16_SFLOAT;
constexpr VkFormat kDepthFormat = VK_FORMAT_D32_SFLOAT;
constexpr VkFormat kLdrFormat = VK_FORMAT_R8G8B8A8_SRGB;

Result<std::vector<uint32_t>> spirv(const char* name) {
    auto s = shader::loadShader(name);
    if (!s) return std::move(s).takeError();
    return std::move(s->spirv);
}

gpu::DrawPush drawPush(const gpu::DrawItem& d, bool hasTangents) {
    gpu::DrawPush p{};
    p.world = d.world;
    p.normal0 = d.normalMatrix[0];
    p.normal1 = d.normalMatrix[1];
    p.normal2 = d.normalMatrix[2];
    p.flags = (hasTangents ? gpu::kDrawHasTangents : 0u) | (d.mirrored ? gpu::kDrawMirrored : 0u);
    return p;
}

void setViewport(VkCommandBuffer cmd, uint32_t w, uint32_t h) {
    VkViewport vp{0, 0, float(w), float(h), 0, 1};
    VkRect2D sc{{0, 0}, {w, h}};
    vkCmdSetViewport(cmd, 0, 1, &vp);
    vkCmdSetScissor(cmd, 0, 1, &sc);
}

// Back-face culling unless double-sided; a mirrored transform turns counter-clockwise faces clockwise.
void setCulling(VkCommandBuffer cmd, const gpu::DrawItem& d) {
    vkCmdSetCullMode(cmd, d.doubleSided ? VK_CULL_MODE_NONE : VK_CULL_MODE_BACK_BIT);
    vkCmdSetFrontFace(cmd, d.mirrored ? VK_FRONT_FACE_CLOCKWISE : VK_FRONT_FACE_COUNTER_CLOCKWISE);
}

}  // namespace

Result<std::unique_ptr<Renderer>> Renderer::create(vk::Context& ctx, uint32_t width, uint32_t height, uint32_t msaa) {
    std::unique_ptr<Renderer> r(new Renderer(ctx));
    PRISM_TRY(r->init(width, height, msaa));
    return r;
}

Renderer::~Renderer() {
    for (VkImageView v : shadowLayerViews_) vkDestroyImageView(ctx_.device(), v, nullptr);
}

Status Renderer::init(uint32_t width, uint32_t height, uint32_t msaa) {
    const auto& limits = ctx_.properties().limits;
    if (width == 0 || height == 0 || width > limits.maxFramebufferWidth || height > limits.maxFramebufferHeight)
        return fail("image size %ux%u is outside 1..%ux%u", width, height, limits.maxFramebufferWidth,
                    limits.maxFramebufferHeight);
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

    auto fwdVs = spirv("render/forward.vert");
    auto fwdFs = spirv("render/forward.frag");
    auto shVs = spirv("render/shadow.vert");
    auto shFs = spirv("render/shadow.frag");
    auto shOpaqueFs = spirv("render/shadow_opaque.frag");
    auto fsVs = spirv("render/fullscreen.vert");
    auto compFs = spirv("render/composite.frag");
    auto compHdrFs = spirv("render/composite_hdr.frag");
    for (auto* s : {&fwdVs, &fwdFs, &shVs, &shFs, &shOpaqueFs, &fsVs, &compFs, &compHdrFs})
        if (!*s) return Error{s->error()};

    vk::GraphicsPipelineDesc d;
    d.vertex = *fwdVs;
    d.fragment = *fwdFs;
    d.name = "forward opaque";
    d.colorFormats = {kHdrFormat};
    d.depthFormat = kDepthFormat;
    d.samples = samples_;
    d.depthTest = d.depthWrite = true;
    d.dynamicCulling = true;
    d.vertexBindings = gpu::GpuScene::vertexBindings();
    d.vertexAttributes = gpu::GpuScene::vertexAttributes();
    auto opaque = vk::createGraphicsPipeline(ctx_, d);
    if (!opaque) return std::move(opaque).takeError();
    opaque_ = std::move(*opaque);

    d.name = "forward blend";
    d.depthWrite = false;
    d.blend = vk::BlendMode::PremultipliedAlpha;
    auto blend = vk::createGraphicsPipeline(ctx_, d);
    if (!blend) return std::move(blend).takeError();
    blend_ = std::move(*blend);

    vk::GraphicsPipelineDesc sh;
    sh.vertex = *shVs;
    sh.fragment = *shOpaqueFs;
    sh.name = "shadow opaque";
    sh.depthFormat = kDepthFormat;
    sh.depthTest = sh.depthWrite = true;
    sh.depthBias = true;
    sh.dynamicCulling = true;
    sh.vertexBindings = gpu::GpuScene::vertexBindings();
    sh.vertexAttributes = gpu::GpuScene::vertexAttributes();
    auto shadowOpaque = vk::createGraphicsPipeline(ctx_, sh);
    if (!shadowOpaque) return std::move(shadowOpaque).takeError();
    shadowOpaque_ = std::move(*shadowOpaque);
    sh.fragment = *shFs;
    sh.name = "shadow mask";
    auto shadowMask = vk::createGraphicsPipeline(ctx_, sh);
    if (!shadowMask) return std::move(shadowMask).takeError();
    shadowMask_ = std::move(*shadowMask);

    vk::GraphicsPipelineDesc comp;
    comp.vertex = *fsVs;
    comp.fragment = *compFs;
    comp.name = "composite";
    comp.colorFormats = {kLdrFormat};
    auto composite = vk::createGraphicsPipeline(ctx_, comp);
    if (!composite) return std::move(composite).takeError();
    composite_ = std::move(*composite);
    comp.fragment = *compHdrFs;
    comp.name = "composite hdr";
    comp.colorFormats = {kLdrFormat, kHdrFormat};
    auto compositeHdr = vk::createGraphicsPipeline(ctx_, comp);
    if (!compositeHdr) return std::move(compositeHdr).takeError();
    compositeHdr_ = std::move(*compositeHdr);

    const VkImageUsageFlags attach = VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT;
    if (samples_ != VK_SAMPLE_COUNT_1_BIT)
        color_ = vk::Image(ctx_, {kHdrFormat, width, height, 1, 1, false, samples_,
                                  attach | VK_IMAGE_USAGE_TRANSIENT_ATTACHMENT_BIT, "msaa colour"});
    depth_ = vk::Image(ctx_, {kDepthFormat, width, height, 1, 1, false, samples_,
                              VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT, "depth"});
    resolved_ = vk::Image(ctx_, {kHdrFormat, width, height, 1, 1, false, VK_SAMPLE_COUNT_1_BIT,
                                 attach | VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT, "hdr"});
    ldr_ = vk::Image(ctx_, {kLdrFormat, width, height, 1, 1, false, VK_SAMPLE_COUNT_1_BIT,
                            attach | VK_IMAGE_USAGE_TRANSFER_SRC_BIT, "ldr"});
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
    frameBuffer_ = vk::Buffer(ctx_, {sizeof(gpu::Frame), VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT, vk::MemoryUsage::Upload,
                                     "frame"});
    ensureShadowLayers(1);
    return {};
}

void Renderer::ensureShadowLayers(uint32_t layers) {
    layers = std::max(layers, 1u);
    if (shadowMap_ && shadowMap_.desc().layers >= layers) return;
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
                          VK_PIPELINE_STAGE_2_CLEAR_BIT, VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT,
                          VK_ACCESS_2_TRANSFER_WRITE_BIT, VK_ACCESS_2_SHADER_SAMPLED_READ_BIT});
    });
}

Result<RenderOutput> Renderer::render(const scene::Scene& scene, const gpu::GpuScene& gs,
                                      const gpu::GpuEnvironment& env, const RenderOptions& options) {
    RenderOutput out;
    EnvironmentInfo envInfo;
    envInfo.present = true;
    envInfo.roughness = env.roughness;
    envInfo.sh9 = env.sh9;
    FrameOptions fo;
    fo.width = width_;
    fo.height = height_;
    fo.shadowMapSize = config::kShadowMapSize;
    fo.debugView = options.debugView;
    FrameData fd = buildFrame(scene, envInfo, fo);
    out.warnings = fd.warnings;
    ensureShadowLayers(uint32_t(fd.shadows.size()));
    std::memcpy(frameBuffer_.mapped(), &fd.frame, sizeof(gpu::Frame));

    // Draw order: opaque, then mask (front to back would help early-z; the order inside a class is the
    // model's), then blend back to front by the distance of each draw's bounds centre from the eye.
    const auto& draws = gs.draws();
    std::vector<uint32_t> opaque, blend;
    for (uint32_t i = 0; i < draws.size(); ++i)
        (draws[i].alphaMode == scene::AlphaMode::Blend ? blend : opaque).push_back(i);
    std::stable_sort(opaque.begin(), opaque.end(), [&](uint32_t a, uint32_t b) {
        return draws[a].alphaMode < draws[b].alphaMode;
    });
    const glm::vec3 eye(fd.frame.cameraPos);
    const glm::vec3 fwd(fd.frame.cameraDir);
    auto depthOf = [&](uint32_t i) { return glm::dot(draws[i].worldBounds.center() - eye, fwd); };
    std::stable_sort(blend.begin(), blend.end(), [&](uint32_t a, uint32_t b) { return depthOf(a) > depthOf(b); });

    if (options.readHdr && !hdrOut_)
        hdrOut_ = vk::Image(ctx_, {kHdrFormat, width_, height_, 1, 1, false, VK_SAMPLE_COUNT_1_BIT,
                                   VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT, "hdr out"});

    // Descriptors of one draw: the frame, the material record and its textures (+ the environment and the shadow
    // maps in the forward pass).
    auto materialDescriptors = [&](vk::Descriptors& ds, const gpu::DrawItem& d) {
        ds.buffer(gpu::kBindingFrame, frameBuffer_);
        ds.buffer(gpu::kBindingMaterial, gs.materialBuffer(), VkDeviceSize(d.material) * gs.materialStride(),
                  sizeof(gpu::Material));
        ds.images(gpu::kBindingMaterialTextures, gs.materialTextures(d.material));
    };
    auto pushForwardDraw = [&](VkCommandBuffer cmd, const vk::Pipeline& p, const gpu::DrawItem& d) {
        vk::Descriptors ds(p);
        materialDescriptors(ds, d);
        ds.image(gpu::kBindingIrradiance, env.irradiance.view(), VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL,
                 env.cubeSampler.handle());
        ds.image(gpu::kBindingSpecular, env.specular.view(), VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL,
                 env.cubeSampler.handle());
        ds.image(gpu::kBindingBrdfLut, env.brdfLut.view(), VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL,
                 env.lutSampler.handle());
        ds.image(gpu::kBindingShadowMap, shadowMap_.view(), VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL,
                 shadowSampler_.handle());
        ds.push(cmd);
    };
    auto bindGeometry = [&](VkCommandBuffer cmd) {
        VkBuffer vb = gs.vertexBuffer().handle();
        VkDeviceSize zero = 0;
        vkCmdBindVertexBuffers(cmd, 0, 1, &vb, &zero);
        vkCmdBindIndexBuffer(cmd, gs.indexBuffer().handle(), 0, VK_INDEX_TYPE_UINT32);
    };
    auto hasTangents = [&](const gpu::DrawItem& d) {
        return scene.model.meshes[d.mesh].primitives[d.primitive].hasTangents;
    };

    ctx_.submitAndWait([&](VkCommandBuffer cmd) {
        timer_.reset(cmd);
        // --- shadow maps ---
        if (!fd.shadows.empty()) {
            timer_.begin(cmd, "shadow");
            const uint32_t size = config::kShadowMapSize;
            vk::imageBarrier(cmd, shadowMap_,
                             {VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_DEPTH_STENCIL_ATTACHMENT_OPTIMAL,
                              VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT,
                              VK_PIPELINE_STAGE_2_EARLY_FRAGMENT_TESTS_BIT | VK_PIPELINE_STAGE_2_LATE_FRAGMENT_TESTS_BIT,
                              VK_ACCESS_2_NONE, VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT |
                                                    VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_READ_BIT});
            for (uint32_t layer = 0; layer < fd.shadows.size(); ++layer) {
                VkRenderingAttachmentInfo da{VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO};
                da.imageView = shadowLayerViews_[layer];
                da.imageLayout = VK_IMAGE_LAYOUT_DEPTH_STENCIL_ATTACHMENT_OPTIMAL;
                da.loadOp = VK_ATTACHMENT_LOAD_OP_CLEAR;
                da.storeOp = VK_ATTACHMENT_STORE_OP_STORE;
                da.clearValue.depthStencil = {0.0f, 0};
                VkRenderingInfo ri{VK_STRUCTURE_TYPE_RENDERING_INFO};
                ri.renderArea = {{0, 0}, {size, size}};
                ri.layerCount = 1;
                ri.pDepthAttachment = &da;
                vkCmdBeginRendering(cmd, &ri);
                setViewport(cmd, size, size);
                vkCmdSetDepthBias(cmd, config::kShadowBiasConstant, 0.0f, config::kShadowBiasSlope);
                // No culling in the light's view: single-sided and double-sided casters alike shadow from both
                // sides, and closed meshes shadow themselves.
                vkCmdSetCullMode(cmd, VK_CULL_MODE_NONE);
                vkCmdSetFrontFace(cmd, VK_FRONT_FACE_COUNTER_CLOCKWISE);
                bindGeometry(cmd);
                for (scene::AlphaMode mode : {scene::AlphaMode::Opaque, scene::AlphaMode::Mask}) {
                    const vk::Pipeline& p = mode == scene::AlphaMode::Opaque ? shadowOpaque_ : shadowMask_;
                    bool bound = false;
                    for (const gpu::DrawItem& d : draws) {
                        if (d.alphaMode != mode) continue;  // BLEND casts no shadow
                        if (!bound) p.bind(cmd), bound = true;
                        vk::Descriptors ds(p);
                        if (mode == scene::AlphaMode::Mask) materialDescriptors(ds, d);
                        else ds.buffer(gpu::kBindingFrame, frameBuffer_);
                        ds.push(cmd);
                        gpu::DrawPush push = drawPush(d, hasTangents(d));
                        push.shadowLayer = layer;
                        p.pushConstants(cmd, push);
                        vkCmdDrawIndexed(cmd, d.indexCount, 1, d.firstIndex, d.vertexOffset, 0);
                    }
                }
                vkCmdEndRendering(cmd);
            }
            vk::imageBarrier(cmd, shadowMap_,
                             {VK_IMAGE_LAYOUT_DEPTH_STENCIL_ATTACHMENT_OPTIMAL, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL,
                              VK_PIPELINE_STAGE_2_LATE_FRAGMENT_TESTS_BIT, VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT,
                              VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT, VK_ACCESS_2_SHADER_SAMPLED_READ_BIT});
            timer_.end(cmd);
        }

        // --- main pass: opaque + mask, skybox, blend, resolve ---
        const bool msaa = samples_ != VK_SAMPLE_COUNT_1_BIT;
        const VkPipelineStageFlags2 attachStages = VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT;
        if (msaa)
            vk::imageBarrier(cmd, color_,
                             {VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL, VK_PIPELINE_STAGE_2_NONE,
                              attachStages, VK_ACCESS_2_NONE, VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT});
        vk::imageBarrier(cmd, resolved_,
                         {VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL,
                          VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT | VK_PIPELINE_STAGE_2_TRANSFER_BIT, attachStages,
                          VK_ACCESS_2_NONE, VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT});
        vk::imageBarrier(cmd, depth_,
                         {VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_DEPTH_STENCIL_ATTACHMENT_OPTIMAL,
                          VK_PIPELINE_STAGE_2_NONE,
                          VK_PIPELINE_STAGE_2_EARLY_FRAGMENT_TESTS_BIT | VK_PIPELINE_STAGE_2_LATE_FRAGMENT_TESTS_BIT,
                          VK_ACCESS_2_NONE, VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT |
                                                VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_READ_BIT});
        VkRenderingAttachmentInfo ca{VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO};
        ca.imageView = msaa ? color_.view() : resolved_.view();
        ca.imageLayout = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL;
        ca.loadOp = VK_ATTACHMENT_LOAD_OP_CLEAR;
        ca.storeOp = msaa ? VK_ATTACHMENT_STORE_OP_DONT_CARE : VK_ATTACHMENT_STORE_OP_STORE;
        ca.clearValue.color = {{0.0f, 0.0f, 0.0f, 0.0f}};  // the background is composited later
        if (msaa) {
            ca.resolveMode = VK_RESOLVE_MODE_AVERAGE_BIT;
            ca.resolveImageView = resolved_.view();
            ca.resolveImageLayout = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL;
        }
        VkRenderingAttachmentInfo da{VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO};
        da.imageView = depth_.view();
        da.imageLayout = VK_IMAGE_LAYOUT_DEPTH_STENCIL_ATTACHMENT_OPTIMAL;
        da.loadOp = VK_ATTACHMENT_LOAD_OP_CLEAR;
        da.storeOp = VK_ATTACHMENT_STORE_OP_DONT_CARE;
        da.clearValue.depthStencil = {0.0f, 0};  // reversed-Z: far
        VkRenderingInfo ri{VK_STRUCTURE_TYPE_RENDERING_INFO};
        ri.renderArea = {{0, 0}, {width_, height_}};
        ri.layerCount = 1;
        ri.colorAttachmentCount = 1;
        ri.pColorAttachments = &ca;
        ri.pDepthAttachment = &da;

        timer_.begin(cmd, "forward");
        vkCmdBeginRendering(cmd, &ri);
        setViewport(cmd, width_, height_);
        auto drawList = [&](const vk::Pipeline& p, const std::vector<uint32_t>& list) {
            if (list.empty()) return;
            p.bind(cmd);
            bindGeometry(cmd);
            for (uint32_t i : list) {
                const gpu::DrawItem& d = draws[i];
                setCulling(cmd, d);
                pushForwardDraw(cmd, p, d);
                p.pushConstants(cmd, drawPush(d, hasTangents(d)));
                vkCmdDrawIndexed(cmd, d.indexCount, 1, d.firstIndex, d.vertexOffset, 0);
                ++out.drawCalls;
                out.triangles += d.indexCount / 3;
            }
        };
        drawList(opaque_, opaque);
        drawList(blend_, blend);
        vkCmdEndRendering(cmd);
        timer_.end(cmd);

        // --- composite + tone map ---
        timer_.begin(cmd, "composite");
        vk::imageBarrier(cmd, resolved_,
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
                              VK_PIPELINE_STAGE_2_TRANSFER_BIT, attachStages, VK_ACCESS_2_NONE,
                              VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT});
            VkRenderingAttachmentInfo a{VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO};
            a.imageView = t->view();
            a.imageLayout = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL;
            a.loadOp = VK_ATTACHMENT_LOAD_OP_DONT_CARE;  // every pixel is written
            a.storeOp = VK_ATTACHMENT_STORE_OP_STORE;
            outs.push_back(a);
        }
        VkRenderingInfo ci{VK_STRUCTURE_TYPE_RENDERING_INFO};
        ci.renderArea = {{0, 0}, {width_, height_}};
        ci.layerCount = 1;
        ci.colorAttachmentCount = uint32_t(outs.size());
        ci.pColorAttachments = outs.data();
        vkCmdBeginRendering(cmd, &ci);
        const vk::Pipeline& cp = hdrOut ? compositeHdr_ : composite_;
        cp.bind(cmd);
        setViewport(cmd, width_, height_);
        vk::Descriptors cds(cp);
        cds.buffer(gpu::kBindingFrame, frameBuffer_);
        cds.image(1, resolved_.view(), VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL, pointSampler_.handle());
        cds.image(gpu::kBindingSpecular, env.specular.view(), VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL,
                  env.cubeSampler.handle());
        cds.push(cmd);
        gpu::TonemapPush tp{};
        tp.exposure = std::exp2(scene.render.exposure);
        tp.mapper = uint32_t(scene.render.tonemap);
        cp.pushConstants(cmd, tp);
        vkCmdDraw(cmd, 3, 1, 0, 0);
        vkCmdEndRendering(cmd);
        for (const vk::Image* t : targets)
            vk::imageBarrier(cmd, *t,
                             {VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL,
                              attachStages, VK_PIPELINE_STAGE_2_TRANSFER_BIT,
                              VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT, VK_ACCESS_2_TRANSFER_READ_BIT});
        timer_.end(cmd);
    });
    out.passes = timer_.results();
    for (const auto& p : out.passes) out.gpuMs += p.ms;

    if (options.readLdr) {
        std::vector<uint8_t> bytes = vk::readbackImage(ctx_, ldr_, 0, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL);
        out.ldr = image::Image(width_, height_, 4);
        for (size_t i = 0; i < bytes.size() && i < out.ldr.pixels.size(); ++i) out.ldr.pixels[i] = float(bytes[i]) / 255.0f;
    }
    if (options.readHdr) {
        std::vector<uint8_t> bytes = vk::readbackImage(ctx_, hdrOut_, 0, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL);
        out.hdr = image::Image(width_, height_, 4);
        const auto* half = reinterpret_cast<const uint16_t*>(bytes.data());
        for (size_t i = 0; i < out.hdr.pixels.size(); ++i) out.hdr.pixels[i] = image::halfToFloat(half[i]);
    }
    return out;
}

}  // namespace prism::passes
