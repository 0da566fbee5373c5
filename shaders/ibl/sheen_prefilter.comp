#version 460
// Charlie-prefiltered radiance for one sheen mip (split sum, n = v = r): brute force over every texel l_j of a
// small radiance level, with its exact solid angle, deterministic and exact up to that level's resolution:
//   LD(n) = sum L_j D(h_j) (n.l_j) dOmega_j / sum D(h_j) (n.l_j) dOmega_j,  h = normalize(n + l)
// With v = n, sin^2(theta_h) = (1 - n.l) / 2, so D(h) is proportional to ((1 - n.l) / 2)^(1 / (2 alpha)) (the
// constant cancels). The Charlie lobe is never a delta: at the smallest alpha (0.07) it is a ring 60-90 degrees
// from n peaking near 83 degrees, so every mip, mip 0 included, is a true convolution. The bright texels are
// added exactly, as in convolve.comp. An upsampled mip (sheen_upsample.comp) is made from two levels made here:
// a rest level (brightCount 0) and a finer bright level (srcSize 0: the bright texels alone, normalised by the
// kernel's integral, which the rest level's weight sum equals). Source texels are staged through shared memory.
#include "shared/ibl.h"
#include "shared/sheen.h"
#include "lib/cube.glsl"

layout(local_size_x = PRISM_IBL_GROUP, local_size_y = PRISM_IBL_GROUP) in;
layout(set = 0, binding = 0, rgba32f) uniform readonly image2DArray src;
layout(set = 0, binding = 1, rgba32f) uniform writeonly image2DArray outCube;
layout(set = 0, binding = 2, std430) readonly buffer Bright { BrightTexel bright[]; };
layout(push_constant, std430) uniform Push { SheenPrefilterParams p; };

shared vec4 tileDir[PRISM_IBL_CONVOLVE_TILE];       // xyz = direction, w = solid angle
shared vec4 tileRadiance[PRISM_IBL_CONVOLVE_TILE];  // rgb = L

// Branches, not a select: lanes of a group see nearby n, so whole tiles behind n skip the pow.
float lobe(float c) {
    float w = 0.0;
    if (c > 0.0) w = c * pow(max(0.5 * (1.0 - c), 0.0), p.exponent);
    return w;
}

void main() {
    const uvec3 id = gl_GlobalInvocationID;
    const bool inside = id.x < p.size && id.y < p.size;
    const vec3 n = cubeTexelDirection(id.z, min(id.xy, uvec2(p.size - 1u)), p.size);
    const uint total = 6u * p.srcSize * p.srcSize;
    vec3 sum = vec3(0.0);
    float weight = 0.0;
    for (uint base = 0u; base < total; base += PRISM_IBL_CONVOLVE_TILE) {
        const uint k = base + gl_LocalInvocationIndex;
        if (k < total) {
            const uint face = k / (p.srcSize * p.srcSize), r = k % (p.srcSize * p.srcSize);
            const uvec2 xy = uvec2(r % p.srcSize, r / p.srcSize);
            tileDir[gl_LocalInvocationIndex] = vec4(cubeTexelDirection(face, xy, p.srcSize),
                                                    cubeTexelSolidAngle(xy, p.srcSize));
            tileRadiance[gl_LocalInvocationIndex] = imageLoad(src, ivec3(xy, face));
        } else {
            tileDir[gl_LocalInvocationIndex] = vec4(0.0);
            tileRadiance[gl_LocalInvocationIndex] = vec4(0.0);
        }
        barrier();
        for (uint i = 0u; i < PRISM_IBL_CONVOLVE_TILE; ++i) {
            const float w = lobe(dot(n, tileDir[i].xyz)) * tileDir[i].w;
            sum += tileRadiance[i].rgb * w;
            weight += w;
        }
        barrier();
    }
    // The bright texels: the same sum in their own tiles.
    for (uint base = 0u; base < p.brightCount; base += PRISM_IBL_CONVOLVE_TILE) {
        const uint k = base + gl_LocalInvocationIndex;
        tileDir[gl_LocalInvocationIndex] = k < p.brightCount ? bright[k].direction : vec4(0.0);
        tileRadiance[gl_LocalInvocationIndex] = k < p.brightCount ? bright[k].radiance : vec4(0.0);
        barrier();
        for (uint i = 0u; i < PRISM_IBL_CONVOLVE_TILE; ++i)
            sum += tileRadiance[i].rgb * (lobe(dot(n, tileDir[i].xyz)) * tileDir[i].w);  // holes stay in the weight
        barrier();
    }
    const vec3 value = p.srcSize > 0u ? sum / max(weight, 1e-30) : sum * p.invLobeIntegral;
    if (inside) imageStore(outCube, ivec3(id), vec4(value, 1.0));
}
