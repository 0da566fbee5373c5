// Prism's tunables, one place, each with why it has its value. Shaders get the ones they need through
// shaders/shared/*.h, which include nothing from here (GLSL cannot); keep the two in step where they overlap.
#pragma once
#include <cstdint>

namespace prism::config {
// Largest environment radiance the bake takes: brighter texels are clamped to it and counted
// (ibl::BakeResult::clampedTexels, a warning). The bake sums millions of texels with weights up to ~1e7 (a
// sharp GGX lobe), which overflowed float to Inf and NaN for inputs near 1e38; 1e20 keeps every sum finite,
// and the brightest real skies (an unclipped sun, ~1e9 cd/m^2) are far below it.
inline constexpr float kMaxEnvironmentRadiance = 1e20f;

// --- Vulkan memory sub-allocator (renderer/vk/memory) ---
// Block size for pooled allocations: big enough that a scene's textures share a handful of blocks, small
// enough that lavapipe (host memory) does not reserve much unused space.
inline constexpr uint64_t kMemoryBlockSize = 64ull << 20;
// Resources at least this large get their own VkDeviceMemory (no fragmentation of the pooled blocks).
inline constexpr uint64_t kDedicatedThreshold = 32ull << 20;

// --- Command submission ---
// Upper bound for one fence wait before we call the device lost (a hang must become an error, not a freeze).
inline constexpr uint64_t kFenceTimeoutNs = 120ull * 1000 * 1000 * 1000;

// --- GPU timing ---
inline constexpr uint32_t kMaxTimestampQueries = 128;  // 64 begin/end pairs per frame or bake

// --- Images ---
inline constexpr uint32_t kMaxImageSide = 16384;  // larger sides are refused as absurd (memory bomb guard)

// --- Scene settings (renderer/scene, the command line, input scripts) ---
// Exposures (EV) beyond +-this are refused: 2^EV must stay a finite float, with headroom for a sun's radiance
// (2^128 overflows to infinity, and the picture to NaN: black in a PNG, NaN in an EXR).
inline constexpr float kMaxExposureEv = 64.0f;

// Triangles the procedural shapes of a scene file may make in all, counted before any is generated: about
// 0.8 GB of host memory (12 bytes of indices per triangle and a 72-byte vertex per two) and as much again on
// the device. A schema-valid sphere grid of 64 x 64 spheres of 256 segments (266 million triangles, 23 GB) had
// run the machine out of memory; sixteen spheres of the most segments (1024: a million triangles each) fit.
inline constexpr uint64_t kMaxProceduralTriangles = 1ull << 24;

}  // namespace prism::config

// --- Image I/O (renderer/image) ---
namespace prism::config {
// KTX2 array textures with more layers are refused as absurd: 2048 is Vulkan's guaranteed maxImageArrayLayers.
inline constexpr uint32_t kMaxTextureLayers = 2048;
}  // namespace prism::config

// --- IBL bake (renderer/ibl) ---
namespace prism::config {
// Smallest specular mip. Below 8x8 a texel spans > 11 degrees and bilinear filtering across face edges is
// visibly wrong; at roughness 1 the GGX lobe is ~hemispherical, which 8x8 faces still resolve.
inline constexpr uint32_t kSpecularMinSize = 8;
inline constexpr uint32_t kSpecularMaxSize = 4096;  // larger cubes are refused (memory and time)
inline constexpr uint32_t kIrradianceSize = 32;     // E/pi is smooth: 32x32 faces are within 0.1% of finer
inline constexpr uint32_t kIrradianceSourceSize = 16;  // radiance level integrated by brute force for E/pi
                                                       // (bright texels are added exactly, at full resolution)
inline constexpr uint32_t kShSourceSize = 64;          // radiance level projected onto SH9
inline constexpr uint32_t kBrdfLutSize = 128;
inline constexpr uint32_t kBrdfLutSamples = 1024;      // Hammersley GGX samples per LUT texel
// Prefilter samples for specular mip m >= 1: kPrefilterBaseSamples << (m - 1), at most kPrefilterMaxSamples.
// Rough mips have few texels, so more samples there cost little and remove the remaining structure.
inline constexpr uint32_t kPrefilterBaseSamples = 128;
inline constexpr uint32_t kPrefilterMaxSamples = 1024;  // = PRISM_IBL_MAX_SAMPLES in shaders/shared/ibl.h
// Filtered importance sampling: LOD = 0.5 log2(sample solid angle / texel solid angle) + bias. Krivanek &
// Colbert use 1 (a footprint twice the sample's share: smoother, but blurrier); against the LD ground truth
// 0 measured 2-3x more accurate on the Blender HDRIs (each sample integrates exactly its share).
inline constexpr float kFisLodBias = 0.0f;
// Rough specular mips are brute-force convolutions of a radiance level whose texels are at most 1/4 of the
// lobe's half-width (>= 16x16 faces), when that costs at most kConvolveBudget texel pairs (6 s^2 x 6 S^2).
inline constexpr double kConvolveTexelsPerLobe = 4.0;
inline constexpr uint32_t kConvolveMinSourceSize = 16;
inline constexpr double kConvolveBudget = 40e6;
// Radiance mip 0 averages (k x source texels per cube texel)^2 bilinear samples per texel (k below).
inline constexpr uint32_t kRadianceSupersample = 2;
// Bright texels (suns, lamps) above kBrightFactor x the mean luminance, at most kMaxBrightTexels of them, are
// integrated exactly instead of through the filtered pyramid (see shaders/shared/ibl.h). Each costs one
// multiply-add per output texel of every pass.
inline constexpr float kBrightFactor = 64.0f;
inline constexpr uint32_t kMaxBrightTexels = 8192;   // source texels taken out (the brightest first)
inline constexpr uint32_t kBrightClusterGrid = 64;   // they are merged into clusters on a cube grid this fine
inline constexpr uint32_t kMaxBrightClusters = 1024; // = the SH pass's spare groups x PRISM_IBL_SH_GROUP
}  // namespace prism::config

// --- GPU scene (renderer/gpu) ---
namespace prism::config {
// Anisotropic filtering for material textures on GPUs (not on CPU devices: see gpu_scene.cpp). 8x removes the
// blur of grazing-angle floors and costs little; 16x is rarely distinguishable.
inline constexpr float kTextureMaxAnisotropy = 8.0f;
// Scene uploads go through one staging buffer and one submit per batch of at most this many bytes: one batch for
// any ordinary scene (DamagedHelmet is ~85 MB), while a scene of dozens of 4k textures does not need a staging
// buffer as large as all of them at once.
inline constexpr uint64_t kUploadBatchBytes = 256ull << 20;
// A Uniform environment's cubes are filled with the constant directly (every prefiltered texel and E/pi of a
// constant are the constant), so tiny cubes are exact: 16x16 specular (2 mips: roughness 0 and 1), 8x8 irradiance.
inline constexpr uint32_t kUniformSpecularSize = 16;
inline constexpr uint32_t kUniformIrradianceSize = 8;
}  // namespace prism::config

// --- Forward renderer (renderer/passes) ---
namespace prism::config {
// Shadow map side per caster (D32, one array layer each). 2048 keeps the default scene's contact shadows
// sharp; lavapipe fills a 2048^2 depth-only layer in a few ms.
inline constexpr uint32_t kShadowMapSize = 2048;
// PCF: four hardware-bilinear compare taps this many texels off the lookup point diagonally, a smooth
// 4x4-texel footprint. Four taps, not a 3x3 grid of nine: texture fetches are what lavapipe pays for.
inline constexpr float kShadowPcfOffset = 1.0f;
// Depth bias of the shadow pass (seed notes' polygon offset: constant + slope-scaled). Negative: reversed Z
// stores the caster nearest the light as the LARGEST depth, so the bias pushes casters away from the light.
inline constexpr float kShadowBiasConstant = -2.0f;
inline constexpr float kShadowBiasSlope = -2.5f;
// Which path a frame takes (RenderOptions::path auto): each opaque or mask draw's cost on either path is
// estimated from the pixels A of its screen rectangle and its triangles T, in units of an untextured forward
// fragment (~75 ns on lavapipe in the hour measured), and summed over the draws; the cheaper sum wins. lavapipe
// shades a 4x4 block for every triangle touching it, so the forward pass grows with T, the more so when the
// blocks run a textured shader; the visibility path's compute shading costs ~3 forward fragments a pixel.
//   forward:    A + T x (textured ? 44 : 10.7)
//   visibility: A x (textured ? 3.0 : 2.7) + T x (textured ? 3.8 : 2.0)
// So a textured draw takes the visibility path above ~0.05 triangles a pixel, an untextured one above ~0.2.
// Fitted (prism-render --bench, 1280x720, 4 samples, GPU ms of one busy hour, forward against visibility) on the
// default scene's floor (2 triangles over 490k pixels: 36.5 against 98) and its 25 spheres (55k triangles over
// 375k: 72 against 83); textured: DamagedHelmet framed (15.5k triangles over 226k: 67 against 54),
// NormalTangentTest (7.8k over 217k: 40.7 against 49.8), WaterBottle (4.5k over 177k: 31.6 against 47) and
// CesiumMan (4.7k over 91k: 15-22 against 19-20). The estimates' ratios are within 0.05 of the measured ones for
// the helmet, NormalTangentTest and WaterBottle, and they order the helmet at orbit radius 6 (forward 92 ms
// against 51) and 1.5 (276 against 345) as measured.
inline constexpr double kForwardPixelCost = 1.0, kForwardTriangleCost = 10.7, kForwardTexturedTriangleCost = 44.0;
inline constexpr double kVisibilityPixelCost = 2.7, kVisibilityTexturedPixelCost = 3.0,
                        kVisibilityTriangleCost = 2.0, kVisibilityTexturedTriangleCost = 3.8;

// The most surface variants (shaders/shared/features.h) a frame's draws get their own pipelines for; beyond it
// every draw shares the union of their features. Each variant is one more LLVM compile on lavapipe on the first
// frame (~0.1-0.3 s) against a shading pass that skips the code of absent features.
inline constexpr uint32_t kMaxSurfaceVariants = 4;

// Levels of detail (scene::Primitive::lods: the automatic procedural spheres): each frame a draw gets its
// coarsest level whose error (how far its silhouette can stray: for a sphere, at the middle of a quad's
// diagonal), at the nearest depth of its bounds, spans less than this many pixels of the image. A quality for
// speed trade, set by the pictures: at two thirds of a pixel the default scene draws its spheres at 32 segments
// instead of 48 (0.49 pixels), 23% fewer instructions a frame, and its picture is 44.9 dB from the 48-segment
// one (24 segments, 0.87 pixels, would be 40.6 dB).
inline constexpr float kLodPixelError = 2.0f / 3.0f;
// The same for the frames of a moving window view (RenderOptions::moving), which also take the spheres' levels
// kept for them (scene::sphereMovingLevels): such a frame is rendered smaller than the window and scaled up, and
// is shown for one frame. At 1.5 pixels the default scene's spheres are drawn at 16 segments in a half-size
// frame of a 1280x720 window (its five farthest at 12: 5082 triangles), where the still rule keeps 24 (13202).
inline constexpr float kMovingLodPixelError = 1.5f;
}  // namespace prism::config

// --- Interactive window (renderer/window, interact::DynamicResolution) ---
namespace prism::config {
// Dynamic resolution: while the view moves, the window renders frames smaller than itself and scales them up,
// sized so that a frame meets this target (the interactive budget: its scene's GPU time plus what no scale
// changes, the present under X, ~17 ms at 1280x720 under Xvfb); a still view is rendered again at full size.
// On lavapipe at 1280x720 the default scene's full frame takes 60-90 ms; a GPU meets the target at full size
// and never scales.
inline constexpr float kDynamicResolutionTargetMs = 33.0f;
// The smallest scale per axis (a quarter of the pixels): below it the moving picture blurs more than a lower
// frame rate costs.
inline constexpr float kDynamicResolutionMinScale = 0.5f;
// Samples per pixel of a moving view's frames (when the scene asks for more): a second renderer draws them. On
// lavapipe 4x MSAA is ~40% of a frame (per-sample depth tests, stores and the composite's resolve: at 640x360
// the default scene 18.1 ms against 10.7 with one sample, the bench scene at 704x396 16.1 against 10.9), time
// the controller gives to pixels instead; a still view is rendered again with the scene's samples.
inline constexpr uint32_t kMovingMsaa = 1;
}  // namespace prism::config
