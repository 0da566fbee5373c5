// What a SPIR-V module needs from the pipeline, read with SPIRV-Cross: descriptor bindings, push constants,
// compute local size, vertex inputs, the stage's own inputs and outputs. merge() combines the stages of one
// pipeline and checks that each stage's inputs are the outputs of the stage before. Reports Vulkan enums so that
// renderer/vk can build layouts directly; makes no Vulkan calls.
#pragma once
#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <vulkan/vulkan_core.h>

#include "core/result.h"

namespace prism::shader {

struct Binding {
    uint32_t set = 0;
    uint32_t binding = 0;
    // UNIFORM_BUFFER, STORAGE_BUFFER, COMBINED_IMAGE_SAMPLER, SAMPLED_IMAGE, STORAGE_IMAGE, SAMPLER,
    // UNIFORM_TEXEL_BUFFER, STORAGE_TEXEL_BUFFER, INPUT_ATTACHMENT, ACCELERATION_STRUCTURE_KHR. SPIR-V cannot
    // say whether a UBO is meant to be dynamic: that is the layout builder's choice.
    VkDescriptorType type = VK_DESCRIPTOR_TYPE_MAX_ENUM;
    uint32_t count = 1;            // descriptors (product of array sizes); 0 when runtimeArray
    bool runtimeArray = false;     // `T name[]`: the count comes from the layout (descriptor indexing)
    VkShaderStageFlags stages = 0;
    std::string name;              // variable name, or the block name for an anonymous block instance
};

struct PushConstants {
    uint32_t offset = 0;           // first member's offset
    uint32_t size = 0;             // bytes from offset to the end of the block; 0 = no push constants
    VkShaderStageFlags stages = 0;
};

struct VertexInput {
    uint32_t location = 0;
    VkFormat format = VK_FORMAT_UNDEFINED;  // from the base type and vector size (float vec3 -> R32G32B32_SFLOAT)
    std::string name;
};

// A user-defined input or output of a stage (built-ins are not listed): what the neighbouring stage must match.
struct InterfaceVariable {
    uint32_t location = 0;
    uint32_t component = 0;
    std::string type;  // GLSL spelling: "vec3", "uint", "mat4", "vec4[2]", "struct { vec3, float }"
    std::string name;
};

struct Reflection {
    std::string source;                   // the name given to reflect() ("a.vert+a.frag" after merge)
    VkShaderStageFlags stages = 0;
    std::vector<Binding> bindings;        // sorted by (set, binding)
    PushConstants pushConstants;
    std::array<uint32_t, 3> localSize{};  // compute only, else zeros (spec-constant sizes: their defaults)
    std::vector<VertexInput> vertexInputs;  // vertex only, sorted by location; matrices take one per column
    // A vertex or fragment stage's own, sorted by (location, component); merge() checks them against each other
    // and keeps none.
    std::vector<InterfaceVariable> stageInputs, stageOutputs;

    const Binding* find(uint32_t set, uint32_t binding) const;  // nullptr if absent
    uint32_t setCount() const;  // 1 + the highest set used, 0 if no bindings
};

// Reflects one module. `name` labels it in errors and merge conflicts.
Result<Reflection> reflect(std::span<const uint32_t> spirv, std::string_view name);

// Combines the stages of one pipeline: bindings at the same set/binding must agree on type and count (else an
// error naming both shaders); stage flags are OR-ed; push constants become one range covering all stages'.
// Every input of the fragment stage must be an output of the vertex stage at the same location and component,
// of the same type (else an error naming both shaders); outputs nothing reads are allowed.
Result<Reflection> merge(std::span<const Reflection> stages);

const char* descriptorTypeName(VkDescriptorType type);  // "uniform buffer", "storage image", ...

}  // namespace prism::shader
