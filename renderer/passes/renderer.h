// The forward renderer: one frame of a scene into an offscreen image, read back for PNG/EXR, with GPU
// timestamps per pass. Passes, in order:
//   shadow     depth of each shadow caster (directional: fitted orthographic; spot: perspective)
//   opaque     OPAQUE then MASK draws, reversed-Z depth (clear 0, GREATER_OR_EQUAL), MSAA
//   blend      BLEND draws sorted back to front, premultiplied alpha, depth test without writes
//   resolve    MSAA average into a single-sample RGBA16F image (dynamic rendering resolve); alpha = coverage
//   composite  the background (environment, blurred environment or colour) behind the resolved image, exposure,
//              tone mapper, sRGB encode into RGBA8 (and the scene-linear image for EXR): one fragment per pixel
// The render targets are made once per size and reused across frames (benchmarks render many).
#pragma once
#include <memory>
#include <vector>

#include "core/result.h"
#include "image/image.h"
#include "passes/frame_data.h"
#include "vk/pipeline.h"
#include "vk/resources.h"
#include "vk/timing.h"

namespace prism::gpu {
class GpuScene;
struct GpuEnvironment;
}  // namespace prism::gpu

namespace prism::passes {

struct RenderOptions {
    uint32_t debugView = gpu::kDebugNone;
    bool readLdr = true;   // tone-mapped sRGB RGBA8 (PNG)
    bool readHdr = false;  // scene-linear radiance x exposure, premultiplied alpha (EXR)
};

struct RenderOutput {
    image::Image ldr;  // RGBA; values are the 8-bit sRGB codes / 255 (write with writePng, no encoding)
    image::Image hdr;  // RGBA float, linear, premultiplied
    std::vector<vk::PassTime> passes;  // GPU ms per pass
    double gpuMs = 0;                  // first pass begin to last pass end (sum of passes)
    uint32_t drawCalls = 0;
    uint64_t triangles = 0;
    std::vector<std::string> warnings;
};

class Renderer {
public:
    // Sizes and sample count are validated (msaa 1, 2, 4 or 8); a count the device does not support falls back
    // to the largest supported one below it, with a warning (samples() says what is used).
    static Result<std::unique_ptr<Renderer>> create(vk::Context& ctx, uint32_t width, uint32_t height, uint32_t msaa);
    ~Renderer();
    Renderer(const Renderer&) = delete;
    Renderer& operator=(const Renderer&) = delete;

    Result<RenderOutput> render(const scene::Scene& scene, const gpu::GpuScene& gpuScene,
                                const gpu::GpuEnvironment& env, const RenderOptions& options = {});

    uint32_t width() const { return width_; }
    uint32_t height() const { return height_; }
    uint32_t samples() const { return uint32_t(samples_); }

private:
    Renderer(vk::Context& ctx) : ctx_(ctx), timer_(ctx) {}
    Status init(uint32_t width, uint32_t height, uint32_t msaa);
    void ensureShadowLayers(uint32_t layers);

    vk::Context& ctx_;
    uint32_t width_ = 0, height_ = 0;
    VkSampleCountFlagBits samples_ = VK_SAMPLE_COUNT_1_BIT;
    vk::Pipeline opaque_, blend_, shadowOpaque_, shadowMask_, composite_, compositeHdr_;
    vk::Image color_;     // MSAA RGBA16F (unused when msaa == 1)
    vk::Image depth_;     // D32, MSAA
    vk::Image resolved_;  // RGBA16F, single sample: the HDR result
    vk::Image ldr_;       // R8G8B8A8_SRGB: tone-mapped, encoded by the attachment store
    vk::Image hdrOut_;    // RGBA16F: composited scene-linear x exposure (EXR), made on first use
    vk::Image shadowMap_; // D32 array, one layer per caster
    std::vector<VkImageView> shadowLayerViews_;
    vk::Sampler shadowSampler_, pointSampler_;
    vk::Buffer frameBuffer_;  // gpu::Frame, host-visible
    vk::GpuTimer timer_;
};

}  // namespace prism::passes
