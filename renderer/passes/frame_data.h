// The per-frame uniform block (shaders/shared/frame.h) from a scene: camera matrices, lights in the GPU's
// units, the shadow casters' fitted light cameras, the environment's parameters. CPU only: tests check it
// without a device.
#pragma once
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "scene/scene.h"
#include "shared/frame.h"

namespace prism::passes {

// What the frame needs to know of the environment (gpu::GpuEnvironment provides it).
struct EnvironmentInfo {
    bool present = false;          // false: no image-based lighting
    std::vector<float> roughness;  // per specular mip
    std::array<std::array<float, 3>, 9> sh9{};
    bool useSh = false;            // diffuse from SH9 instead of the irradiance cube
    float radianceScale = 1.0f;    // the cubes hold radiance / this (gpu::GpuEnvironment::radianceScale)
};

struct ShadowCaster {
    uint32_t light = 0;  // index into scene.model.lights
    glm::mat4 viewProj{1};
    float texelWorld = 0;  // world size of one shadow-map texel at the receiver (normal offset)
    uint32_t texels = 0;   // the side of the layer's top-left square that holds the map (FrameOptions)
};

struct FrameData {
    gpu::Frame frame{};
    std::vector<ShadowCaster> shadows;  // layer i of the shadow map array
    std::vector<std::string> warnings;  // dropped lights, ...
};

struct FrameOptions {
    uint32_t width = 0, height = 0;
    // The projection's aspect when the camera gives none; 0: width / height. A smaller frame of the window's
    // view (dynamic resolution) keeps the window's, since the frame is stretched to the window's size.
    float aspect = 0.0f;
    uint32_t shadowMapSize = 2048;
    // The side of the top-left square of each shadow-map layer that the map is rendered into (0: the whole
    // layer): a moving view's smaller frame (the window's dynamic resolution) gets coarser shadows as well, whose
    // pass costs its texels. viewProj maps the light's view onto that square; lookups beyond it are unshadowed.
    uint32_t shadowTexels = 0;
    uint32_t debugView = gpu::kDebugNone;
    float maxRadiance = 65504.0f;  // the largest value the radiance targets hold (half float's; Frame.exposure.y)
};

FrameData buildFrame(const scene::Scene& scene, const EnvironmentInfo& env, const FrameOptions& options);

// Whether any model's bounding box reaches into the camera's view (false: the camera looks away from them all).
bool anythingInView(const scene::Scene& scene, float aspect);

}  // namespace prism::passes
