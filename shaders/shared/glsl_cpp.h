// Prelude for headers shared by C++ and GLSL (shaders/shared/*.h). Include it first; then write structs,
// constants and small functions once, in the common subset of both languages:
//
//   PRISM_GPU_BEGIN                                   // C++: namespace prism::gpu {   GLSL: nothing
//   PRISM_CONST uint kFooBinding = 2;                 // C++: inline constexpr         GLSL: const
//   struct Foo { vec4 colour; uint count; uint pad0, pad1, pad2; };
//   PRISM_FN uint fooHash(uint x) { return x * 0x9e3779b9u; }   // C++: inline constexpr  GLSL: nothing
//   PRISM_GPU_END
//   #ifdef __cplusplus
//   static_assert(sizeof(prism::gpu::Foo) == 32);                // C++ only (GLSL has no variadic macros)
//   #endif
//
// Types: float, int, uint, vec2-4, ivec2-4, uvec2-4, mat3, mat4 (glm in C++). uint is uint32_t; uint literals
// need the u suffix in both languages, and uint arithmetic wraps in both (unsigned in C++, no UB).
//
// Layout rules (check every struct with a static_assert of sizeof in C++):
// - glm::vec3 is 12 bytes with 4-byte alignment, but in std140 and std430 a vec3 is aligned to 16: never put
//   a vec3 where it is followed by anything but a scalar; use vec4, or vec3 + one float/uint filling the slot.
// - std140 (uniform blocks) rounds arrays elements and nested structs up to 16 bytes: prefer vec4/uvec4
//   arrays, or use std430 (storage buffers, push constants), where scalar arrays are tightly packed.
// - mat3 is three vec4 columns in both std140 and std430 (48 bytes), but glm::mat3 is 36: avoid mat3 in shared
//   structs; use mat4 or three vec4s.
// - bool is 4 bytes in GLSL blocks and 1 in C++: use uint.
#ifndef PRISM_SHARED_GLSL_CPP_H
#define PRISM_SHARED_GLSL_CPP_H

#ifdef __cplusplus
#include <cstdint>

#include <glm/glm.hpp>

namespace prism::gpu {
using uint = uint32_t;
using vec2 = glm::vec2;
using vec3 = glm::vec3;
using vec4 = glm::vec4;
using ivec2 = glm::ivec2;
using ivec3 = glm::ivec3;
using ivec4 = glm::ivec4;
using uvec2 = glm::uvec2;
using uvec3 = glm::uvec3;
using uvec4 = glm::uvec4;
using mat3 = glm::mat3;  // for functions only (see the layout rules: never in a shared struct)
using mat4 = glm::mat4;
// GLSL built-ins that shared functions call unqualified.
using glm::clamp;
using glm::dot;
using glm::exp2;
using glm::log2;
using glm::max;
using glm::min;
using glm::mix;
using glm::pow;
}  // namespace prism::gpu

#define PRISM_GPU_BEGIN namespace prism::gpu {
#define PRISM_GPU_END }
#define PRISM_CONST inline constexpr
#define PRISM_FN inline constexpr
#define PRISM_INLINE inline  // functions calling GLSL built-ins (glm's are not constexpr)
#else
#define PRISM_GPU_BEGIN
#define PRISM_GPU_END
#define PRISM_CONST const
#define PRISM_FN
#define PRISM_INLINE
#endif

#endif  // PRISM_SHARED_GLSL_CPP_H
