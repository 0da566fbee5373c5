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
};

struct FrameData {
    gpu::Frame frame{};
    std::vector<ShadowCaster> shadows;  // layer i of the shadow map array
    std::vector<std::string> warnings;  // dropped lights, ...
};

struct FrameOptions {
    uint32_t width = 0, height = 0;
    uint32_t shadowMapSize = 2048;
    uint32_t debugView = gpu::kDebugNone;
    float maxRadiance = 65504.0f;  // the largest value the radiance targets hold (half float's; Frame.exposure.y)
};

FrameData buildFrame(const scene::Scene& scene, const EnvironmentInfo& env, const FrameOptions& options);

// Whether any model's bounding box reaches into the camera's view (false: the camera looks away from them all).
bool anythingInView(const scene::Scene& scene, float aspect);

}  // namespace prism::passes
