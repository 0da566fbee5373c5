#version 460
#extension GL_EXT_control_flow_attributes : require
// Brute-force convolution of a small radiance level, deterministic and exact up to that level's resolution:
// every source texel l_j, with its exact solid angle, contributes L_j w(n.l_j) dOmega_j.
//   irradiance (alpha < 0):  E(n)/pi = (1/pi) sum L_j max(0, n.l_j) dOmega_j
//   GGX (alpha >= 0):        LD(n) = sum L_j D(h_j) (n.l_j) dOmega_j / sum D(h_j) (n.l_j) dOmega_j,
//                            h = normalize(n + l), so (n.h)^2 = (1 + n.l) / 2: no normalisation needed
// Used for the irradiance cube and for the rough specular mips, whose lobes span many source texels.
// Source texels are staged through shared memory in tiles, with their directions and solid angles.
#include "shared/ibl.h"
#include "lib/cube.glsl"

layout(local_size_x = PRISM_IBL_GROUP * PRISM_IBL_GROUP) in;
layout(set = 0, binding = 0, rgba32f) uniform readonly image2DArray src;
layout(set = 0, binding = 1, rgba32f) uniform writeonly image2DArray outCube;
layout(set = 0, binding = 2, std430) readonly buffer Bright { BrightTexel bright[]; };
layout(push_constant, std430) uniform Push { ConvolveParams p; };

shared vec4 tileDir[PRISM_IBL_CONVOLVE_TILE];       // xyz = direction, w = solid angle
shared vec4 tileRadiance[PRISM_IBL_CONVOLVE_TILE];  // rgb = L

// Each invocation computes BLOCK consecutive output texels (in the order face, row, column), so that every source
// texel read from shared memory serves BLOCK outputs: on lavapipe the loads and the loop, not the arithmetic,
// bound the pass, and 16 outputs per load made it 4-6x faster than one. Consecutive indices, not a square block,
// keep the small mips (8x8 faces) from computing texels that do not exist. One loop serves both kernels and the
// bright texels (irradiance is the GGX form with alpha = 1, where D is constant), and it stays a loop
// ([[dont_unroll]]): the body is already unrolled BLOCK times, and unrolling the tile too made LLVM's first
// compile (empty Mesa shader cache) ~0.25 s longer for no measurable gain.
#define BLOCK PRISM_IBL_CONVOLVE_BLOCK

void main() {
    const uint faceTexels = p.size * p.size;
    vec3 n[BLOCK];
    uvec3 at[BLOCK];  // (x, y, face) of each output
    bool inside[BLOCK];
    vec3 sum[BLOCK];
    float weight[BLOCK];
    for (uint b = 0u; b < BLOCK; ++b) {
        inside[b] = gl_GlobalInvocationID.x * BLOCK + b < 6u * faceTexels;
        const uint k = min(gl_GlobalInvocationID.x * BLOCK + b, 6u * faceTexels - 1u);
        const uint r = k % faceTexels;
        at[b] = uvec3(r % p.size, r / p.size, k / faceTexels);
        n[b] = cubeTexelDirection(at[b].z, at[b].xy, p.size);
        sum[b] = vec3(0.0);
        weight[b] = 0.0;
    }
    const bool ggx = p.alpha >= 0.0;
    const float a2 = ggx ? p.alpha * p.alpha : 1.0;
    // The source texels, then the bright texels. These have w = 0 in tileRadiance: they add to the sum but not to the weight, since the holes they left in the source
    // still count in the denominator.
    const uint total = 6u * p.srcSize * p.srcSize, all = total + p.brightCount;
    for (uint base = 0u; base < all; base += PRISM_IBL_CONVOLVE_TILE) {
        const uint k = base + gl_LocalInvocationIndex;
        if (k < total) {
            const uint face = k / (p.srcSize * p.srcSize), r = k % (p.srcSize * p.srcSize);
            const uvec2 xy = uvec2(r % p.srcSize, r / p.srcSize);
            tileDir[gl_LocalInvocationIndex] = vec4(cubeTexelDirection(face, xy, p.srcSize),
                                                    cubeTexelSolidAngle(xy, p.srcSize));
            tileRadiance[gl_LocalInvocationIndex] = vec4(imageLoad(src, ivec3(xy, face)).rgb, 1.0);
        } else if (k < all) {
            tileDir[gl_LocalInvocationIndex] = bright[k - total].direction;
            tileRadiance[gl_LocalInvocationIndex] = vec4(bright[k - total].radiance.rgb, 0.0);
        } else {
            tileDir[gl_LocalInvocationIndex] = vec4(0.0);
            tileRadiance[gl_LocalInvocationIndex] = vec4(0.0);
        }
        barrier();
        [[dont_unroll]] for (uint i = 0u; i < PRISM_IBL_CONVOLVE_TILE; ++i) {
            const vec4 dir = tileDir[i];
            const vec4 radiance = tileRadiance[i];
            for (uint b = 0u; b < BLOCK; ++b) {
                const float c = dot(n[b], dir.xyz);
                const float d = 0.5 * (1.0 + c) * (a2 - 1.0) + 1.0;  // (n.h)^2 (alpha^2 - 1) + 1
                const float w = c > 0.0 ? c * dir.w / (d * d) : 0.0;  // D up to the constant alpha^2/pi
                sum[b] += radiance.rgb * w;
                weight[b] += w * radiance.w;
            }
        }
        barrier();
    }
    for (uint b = 0u; b < BLOCK; ++b) {
        const vec3 value = ggx ? sum[b] / max(weight[b], 1e-30) : sum[b] * (1.0 / PI);
        if (inside[b]) imageStore(outCube, ivec3(at[b]), vec4(value, 1.0));
    }
}
