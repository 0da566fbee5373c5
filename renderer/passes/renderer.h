// The renderer: one frame of a scene into an offscreen image, read back for PNG/EXR, with GPU timestamps per
// pass. Passes, in order:
//   shadow     depth of each shadow caster (directional: fitted orthographic; spot: perspective)
//   then one of two paths to the frame's radiance (RGBA16F or RGBA32F, premultiplied, alpha = coverage):
//   forward    OPAQUE then MASK draws, reversed-Z depth (clear 0, GREATER_OR_EQUAL), MSAA; BLEND draws sorted
//              back to front, premultiplied alpha, depth test without writes; with MSAA the samples are stored
//              and the composite averages them (a resolve pass of its own cost lavapipe more)
//   or, when the frame has no BLEND draw and no debug view and its meshes are fine for their size on screen
//   (RenderOptions::path; config.h's path costs):
//   visibility OPAQUE then MASK draws, storing per sample which triangle it sees (render/vis.frag), MSAA
//   shade      compute, per draw: classify the pixels of its screen rectangle with its samples into a list,
//              then shade each listed pixel's surfaces once with the forward pass's code, weighted by their
//              samples (render/classify.glsl, render/shade.glsl; indirect dispatches over the lists)
//   composite  the background (environment, blurred environment or colour) behind the resolved image, exposure,
//              tone mapper, sRGB encode into RGBA8 (and the scene-linear image for EXR): one fragment per pixel
// Both paths give the same picture up to the shading of internal edges (the visibility path shades a smooth
// surface once per pixel where MSAA shades each triangle); on lavapipe the visibility path is several times
// faster on fine meshes, because lavapipe shades fragments in 4x4 blocks for every triangle touching a block.
// The forward, shade and composite pipelines are specialised (shaders/shared/features.h, surface_features.h):
// each draw's pipeline compiles out the material, vertex and light features it does not use, and the composite
// has only the frame's tone mapper and background, since lavapipe runs both sides of every branch. They are
// made on first use, per distinct variant.
// The render targets are made once per size and reused across frames (benchmarks render many).
#pragma once
#include <array>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <tuple>
#include <vector>

#include "core/result.h"
#include "image/image.h"
#include "passes/frame_data.h"
#include "vk/pipeline.h"
#include "vk/resources.h"
#include "vk/timing.h"

namespace prism::gpu {
class GpuScene;
struct DrawItem;
struct GpuEnvironment;
}  // namespace prism::gpu

namespace prism::passes {

namespace detail {
// A loaded shader module and how errors name it (the source file compiled, or the embedded name).
struct LoadedShader {
    std::vector<uint32_t> spirv;
    std::string file;
};
}  // namespace detail

enum class ShadingPath { Auto, Forward, Visibility };

// The format of the radiance targets (the forward pass's colour, the shade pass's output, the EXR image): half
// float (the default: half the memory and bandwidth), or 32-bit float for an EXR of float precision.
enum class HdrTargets { Half, Float };
// The tone-mapped image's channel order (both 8-bit sRGB). Bgra for a window whose swapchain images are
// B8G8R8A8, so that the frame is copied into them rather than blitted: on lavapipe a blit is a full-screen
// draw (~2.4 ms at 1280x720), a copy a memcpy. readLdr() gives RGBA either way.
enum class LdrOrder { Rgba, Bgra };

struct RenderOptions {
    uint32_t debugView = gpu::kDebugNone;
    bool readLdr = true;   // tone-mapped sRGB RGBA8 (PNG)
    bool readHdr = false;  // scene-linear radiance x exposure, premultiplied alpha (EXR)
    bool wireframe = false;  // every triangle edge over the tone-mapped image (needs fillModeNonSolid)
    // Keep the shadow maps of the last frame when nothing they depend on changed (the same GpuScene, casters and
    // light matrices; the directional fit follows the camera, so a moving view re-renders them). false: render
    // them every frame (benchmarks of the shadow pass).
    bool cacheShadows = true;
    // Auto: the visibility path where it is allowed and expected to be faster (see renderer.h's top comment);
    // Visibility: wherever it is allowed (no BLEND draw, no debug view, a device with standard sample locations
    // and the target formats' storage and sampled-MSAA support); Forward: never. Tests compare the two.
    ShadingPath path = ShadingPath::Auto;
    // Specialised pipelines (shaders/shared/features.h; the composite's tone mapper and background); false:
    // the generic shaders for every draw, which test at run time what the specialised ones fix. Tests compare.
    bool specialize = true;
    // The frame's size inside the targets, from their top-left corner: every pass draws, and the image holds,
    // only that rectangle, with the camera's aspect and field of view unchanged (a smaller frame of the same
    // view). {0, 0}: the whole target, as headless renders always use. The window's dynamic resolution renders
    // smaller frames while the view moves and scales them up into the window.
    VkExtent2D extent{0, 0};
    // The frame is one of a moving view (the window's, while it moves): levels of detail may stray further
    // (passes/lod.h, config::kMovingLodPixelError). A still or headless picture never sets it.
    bool moving = false;
};

struct RenderOutput {
    image::Image ldr;  // RGBA; values are the 8-bit sRGB codes / 255 (write with writePng, no encoding)
    image::Image hdr;  // RGBA float, linear, premultiplied
    std::vector<vk::PassTime> passes;  // GPU ms per pass
    double gpuMs = 0;                  // first pass begin to last pass end (sum of passes)
    bool shadowsRendered = false;      // false: no caster, or the cached shadow maps were still valid
    bool visibility = false;           // the frame took the visibility path (else the forward pass)
    uint32_t drawCalls = 0;
    uint64_t triangles = 0;
    std::vector<std::string> warnings;
};

// What record() reports about the frame it recorded (timings come later, from passTimes()).
struct FrameStats {
    uint32_t shadowMaps = 0;       // casters with a shadow map this frame
    bool shadowsRendered = false;  // false with shadowMaps > 0: the maps were kept from an earlier frame
    bool visibility = false;       // the frame took the visibility path
    uint32_t shadeDispatches = 0;  // visibility path: draws shaded (those with pixels on screen)
    uint32_t drawCalls = 0;
    uint64_t triangles = 0;
    std::vector<std::string> warnings;
    // Pipelines made on first use that the frame wanted and could not make (a broken shader in a hot-reload
    // folder): the frame went without them, as `unavailable` says ("debug views and wireframe unavailable:
    // ERROR"); render() fails with the error alone.
    std::string pipelineError;
    std::vector<std::string> unavailable;
};

class Renderer {
public:
    // Frames that may be in flight at once (record() slots: each has its own frame data and timestamp pool; the
    // render targets are shared, and each frame's first barriers wait for the previous frame's use of them).
    static constexpr uint32_t kSlots = 2;

    // Sizes and sample count are validated (msaa 1, 2, 4 or 8); a count the device does not support falls back
    // to the largest supported one below it, with a warning (samples() says what is used). `shaderDir` empty:
    // the embedded SPIR-V; else every shader is compiled from that folder (hot reload, PRISM_SHADER_DIR).
    // `targets`: the radiance targets' format (HdrTargets); `order`: the tone-mapped image's (LdrOrder).
    static Result<std::unique_ptr<Renderer>> create(vk::Context& ctx, uint32_t width, uint32_t height, uint32_t msaa,
                                                    const std::filesystem::path& shaderDir = {},
                                                    HdrTargets targets = HdrTargets::Half,
                                                    LdrOrder order = LdrOrder::Rgba);
    ~Renderer();
    Renderer(const Renderer&) = delete;
    Renderer& operator=(const Renderer&) = delete;

    // One frame, submitted and waited for, read back as RenderOptions asks (slot 0). A pipeline that the frame
    // needs and cannot make (FrameStats::pipelineError) is an error.
    Result<RenderOutput> render(const scene::Scene& scene, const gpu::GpuScene& gpuScene,
                                const gpu::GpuEnvironment& env, const RenderOptions& options = {});

    // Records one frame into `cmd` for a caller that submits it itself (the window's frame loop). The tone-mapped
    // image is ldrImage(), left in TRANSFER_SRC_OPTIMAL (and the EXR image when options.readHdr), which the
    // caller may also copy into. The caller must not record `slot` again before that submission completed;
    // passTimes(slot) then gives its timings.
    FrameStats record(VkCommandBuffer cmd, uint32_t slot, const scene::Scene& scene, const gpu::GpuScene& gpuScene,
                      const gpu::GpuEnvironment& env, const RenderOptions& options = {});
    std::vector<vk::PassTime> passTimes(uint32_t slot);
    const vk::Image& ldrImage() const { return ldr_; }
    VkFormat ldrFormat() const { return ldrFormat_; }
    // Reads the last frame's tone-mapped image (RGBA, the sRGB codes / 255), after its submission completed.
    image::Image readLdr();

    // New render-target size; the device must be idle (no frame in flight uses the old targets). Targets the
    // device cannot hold fail with a message and leave the renderer at its old size, still usable.
    Status resize(uint32_t width, uint32_t height);
    // Recompiles every shader from `shaderDir` and swaps the pipelines in; on a compile error the old pipelines
    // stay and the error ("FILE:LINE: error: ...") is returned. Every shader the renderer may use is compiled and
    // checked, also those of pipelines made on first use that are not in use (the debug views, the wireframe,
    // the visibility path, other sample counts' shade passes); their pipelines are then made from the shaders
    // checked here. The device must be idle.
    Status reloadShaders(const std::filesystem::path& shaderDir);
    // Every source file the last compile from a folder read (empty for embedded SPIR-V): what to watch.
    const std::vector<std::filesystem::path>& shaderFiles() const { return shaderFiles_; }

    uint32_t width() const { return width_; }
    uint32_t height() const { return height_; }
    uint32_t samples() const { return uint32_t(samples_); }

private:
    // What the composite reads: the resolved image, the forward pass's multisampled colour (which it resolves),
    // or nothing (the background alone: the pixels outside the visibility path's draws, where the resolved image
    // is transparent black).
    enum class CompositeInput { Resolved, Msaa, None };
    // The forward pass's pipelines of one surface variant (shared/features.h): opaque and mask draws, blend draws.
    struct ForwardPipelines {
        vk::Pipeline opaque, blend;
    };

    // The forward and composite pipelines are specialised (surface features; tone mapper and background) and
    // made on first use from the SPIR-V kept here, which createPipelines checked.
    struct Pipelines {
        vk::Pipeline shadowOpaque, shadowMask;
        detail::LoadedShader forwardVs, forwardFs, compositeVs;
        // The composite's fragment shaders by [CompositeInput][writes the HDR image too].
        std::array<std::array<detail::LoadedShader, 2>, 3> compositeFs;
        std::map<uint32_t, ForwardPipelines> forward;  // by kSurfaceFeatures
        // by (input, hdr, tone mapper, background)
        std::map<std::tuple<CompositeInput, bool, uint32_t, uint32_t>, vk::Pipeline> composite;
        std::vector<std::filesystem::path> files;
    };
    // The visibility path's, made on the first frame that takes it (with the forward path's fallback there); the
    // shade pipelines per surface variant, on first use. Made from VisibilityShaders: loaded and checked by a
    // reload (vk::check*Pipeline, no Vulkan object), or on first use.
    struct VisibilityShaders {
        detail::LoadedShader visVs, visMaskVs, visFs, visMaskFs, shadeCs, classifyCs;
        std::vector<std::filesystem::path> files;
    };
    struct VisibilityPipelines {
        vk::Pipeline visOpaque, visMask, classify;
        detail::LoadedShader shadeCs;
        std::map<uint32_t, vk::Pipeline> shade;  // by kSurfaceFeatures
        std::vector<std::filesystem::path> files;
    };
    Renderer(vk::Context& ctx) : ctx_(ctx) {}
    Status init(uint32_t width, uint32_t height, uint32_t msaa, const std::filesystem::path& shaderDir);
    // Made on first use (most frames need neither): forward_debug.frag's variants and the wireframe, from
    // ExtraShaders (loaded and checked by a reload, or on first use).
    struct ExtraShaders {
        detail::LoadedShader forwardVs, debugFs, wireFs;
        std::vector<std::filesystem::path> files;
    };
    struct ExtraPipelines {
        vk::Pipeline opaqueDebug, blendDebug;
        vk::Pipeline wireframe;  // empty without fillModeNonSolid
        std::vector<std::filesystem::path> files;
    };
    Result<Pipelines> createPipelines(const std::filesystem::path& shaderDir) const;
    // The specialised variants, made on first use.
    const vk::Pipeline& forwardPipeline(uint32_t features, bool blend);
    const vk::Pipeline& shadePipeline(uint32_t features);
    const vk::Pipeline& compositePipeline(CompositeInput input, bool hdr, uint32_t toneMapper, uint32_t background);
    // The features and formats the visibility path needs at `samples`.
    bool visibilitySupported(VkSampleCountFlagBits samples) const;
    bool wireframeSupported() const;  // fillModeNonSolid
    // Compiled (from `shaderDir`, or embedded when empty) and checked, no Vulkan object made.
    Result<VisibilityShaders> loadVisibilityShaders(const std::filesystem::path& shaderDir) const;
    // The shade and classify shaders of a sample count, compiled and checked.
    Status loadShadeShaders(const std::filesystem::path& shaderDir, VkSampleCountFlagBits samples,
                            detail::LoadedShader& shade, detail::LoadedShader& classify,
                            std::vector<std::filesystem::path>& files) const;
    Result<VisibilityPipelines> createVisibilityPipelines(const VisibilityShaders& shaders) const;
    // Empty on success, else the error; a first use that failed gives its error again, without compiling, until
    // the next reload (a frame loop asks every frame).
    std::string ensureVisibilityPipelines();
    Result<ExtraShaders> loadExtraShaders(const std::filesystem::path& shaderDir) const;
    Result<ExtraPipelines> createExtraPipelines(const ExtraShaders& shaders) const;
    std::string ensureExtraPipelines();  // as ensureVisibilityPipelines
    Status checkSize(uint32_t width, uint32_t height) const;  // 1..the device's framebuffer limits
    void createTargets();
    // The visibility pass and the shade dispatches of record() (`list`: the opaque then mask draws, `rects`
    // their screen rectangles, `features` every draw's surface variant), leaving resolved_ in GENERAL after
    // compute writes.
    // `draws`: the frame's (at their levels of detail); `list`: which of them, by index.
    void recordVisibility(VkCommandBuffer cmd, uint32_t slot, const gpu::GpuScene& gs, const gpu::GpuEnvironment& env,
                          const std::vector<gpu::DrawItem>& draws, const std::vector<uint32_t>& list,
                          const std::vector<VkRect2D>& rects,
                          const std::vector<uint32_t>& features, FrameStats& out);
    void ensureShadowLayers(uint32_t layers);
    // Set 0 of a draw: the frame, its material record and textures (bindMaterial); bindSurface adds what the
    // surface shading samples (the environment and the shadow maps): forward.frag and shade.glsl.
    void bindMaterial(vk::Descriptors& ds, uint32_t slot, const gpu::GpuScene& gs, const gpu::DrawItem& d) const;
    void bindSurface(vk::Descriptors& ds, uint32_t slot, const gpu::GpuScene& gs, const gpu::GpuEnvironment& env,
                     const gpu::DrawItem& d) const;

    vk::Context& ctx_;
    uint32_t width_ = 0, height_ = 0;
    VkExtent2D frame_{0, 0};  // the frame being recorded: RenderOptions::extent, clamped to the targets
    VkSampleCountFlagBits samples_ = VK_SAMPLE_COUNT_1_BIT;
    VkFormat hdrFormat_ = VK_FORMAT_R16G16B16A16_SFLOAT;  // HdrTargets: RGBA16F or RGBA32F
    VkFormat ldrFormat_ = VK_FORMAT_R8G8B8A8_SRGB;        // LdrOrder: R8G8B8A8_SRGB or B8G8R8A8_SRGB
    bool floatTargets() const { return hdrFormat_ == VK_FORMAT_R32G32B32A32_SFLOAT; }
    Pipelines p_;
    std::unique_ptr<ExtraPipelines> extras_;
    std::unique_ptr<VisibilityPipelines> vis_;
    // Checked by the last reload while not in use: what their first use makes its pipelines of.
    std::optional<ExtraShaders> extraShaders_;
    std::optional<VisibilityShaders> visShaders_;
    std::string extrasError_, visError_;  // a first use that failed (cleared by a reload that succeeds)
    bool visSupported_ = false;  // visibilitySupported(), once
    std::filesystem::path shaderDir_;  // what the pipelines were compiled from (empty: embedded)
    std::vector<std::filesystem::path> shaderFiles_;
    vk::Image color_;     // MSAA hdrFormat_, the forward pass's (unused when msaa == 1); the composite resolves it
    vk::Image depth_;     // D32, MSAA (sampled by the shade pass)
    vk::Image visIds_;    // R32_SFLOAT, MSAA: 1 + the triangle each sample sees (visibility path, made on use)
    vk::Image resolved_;  // hdrFormat_, single sample: the visibility path's output, or the forward pass's at msaa 1
    vk::Image ldr_;       // ldrFormat_: tone-mapped, encoded by the attachment store
    vk::Image hdrOut_;    // hdrFormat_: composited scene-linear x exposure (EXR), made on first use
    vk::Image shadowMap_; // D32 array, one layer per caster
    std::vector<VkImageView> shadowLayerViews_;
    // What the shadow maps hold: the scene and the casters' matrices (empty: nothing valid).
    struct ShadowKey {
        uint64_t scene = 0;
        std::vector<glm::mat4> viewProj;
        std::vector<uint32_t> firstIndex;  // each draw's, which tells its level of detail
        uint32_t texels = 0;               // the side of the square of each layer that the maps fill
        bool operator==(const ShadowKey&) const = default;
    } shadowKey_;
    static ShadowKey shadowKeyOf(const gpu::GpuScene& gs, const FrameData& fd, std::span<const gpu::DrawItem> draws);
    vk::Sampler shadowSampler_, pointSampler_;
    vk::Buffer frameBuffers_[kSlots];  // gpu::Frame per slot, host-visible
    vk::Buffer visDraws_[kSlots];      // gpu::VisDraw per opaque/mask draw and slot, host-visible, grown on demand
    vk::Buffer visWork_[kSlots];       // the shade pass's work lists per slot (shared/frame.h VisListHeader)
    std::unique_ptr<vk::GpuTimer> timers_[kSlots];
};

}  // namespace prism::passes
