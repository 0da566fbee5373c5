#version 460
// GGX-prefiltered radiance for one mip (split sum, n = v = r): LD(n) = sum L(l) (n.l) / sum (n.l) over GGX
// importance samples, each read from the radiance pyramid at the LOD its pdf and solid angle call for
// (filtered importance sampling, Krivanek & Colbert 2007). The host precomputes the tangent-space sample
// directions and LODs (the same for every texel, because n = v), so the loop is one fetch and one FMA per texel.
#include "shared/ibl.h"
#include "lib/cube.glsl"

layout(local_size_x = PRISM_IBL_GROUP, local_size_y = PRISM_IBL_GROUP) in;
layout(set = 0, binding = 0) uniform samplerCube radiance;
layout(set = 0, binding = 1, rgba32f) uniform writeonly image2DArray outLevel;
layout(set = 0, binding = 2, std140) uniform Samples { vec4 samples[PRISM_IBL_MAX_SAMPLES]; };
layout(set = 0, binding = 3, std430) readonly buffer Bright { BrightTexel bright[]; };
layout(push_constant, std430) uniform Push { PrefilterParams p; };

// Each invocation computes PF_BLOCK texels along a row, sharing each sample's load and the loop.
#define PF_BLOCK PRISM_IBL_PREFILTER_BLOCK

void main() {
    const uvec3 id = gl_GlobalInvocationID;
    vec3 n[PF_BLOCK], t[PF_BLOCK], bt[PF_BLOCK], sum[PF_BLOCK];
    for (uint k = 0u; k < PF_BLOCK; ++k) {
        n[k] = cubeTexelDirection(id.z, min(uvec2(id.x * PF_BLOCK + k, id.y), uvec2(p.size - 1u)), p.size);
        // Orthonormal basis around n without branches on the axis (Duff et al. 2017).
        const float sgn = n[k].z >= 0.0 ? 1.0 : -1.0;
        const float a = -1.0 / (sgn + n[k].z);
        const float b = n[k].x * n[k].y * a;
        t[k] = vec3(1.0 + sgn * n[k].x * n[k].x * a, sgn * b, -sgn * n[k].x);
        bt[k] = vec3(b, sgn + n[k].y * n[k].y * a, -n[k].y);
        sum[k] = vec3(0.0);
    }
    float weight = 0.0;
    for (uint i = 0u; i < p.sampleCount; ++i) {
        const vec4 s = samples[i];
        for (uint k = 0u; k < PF_BLOCK; ++k) {
            const vec3 l = t[k] * s.x + bt[k] * s.y + n[k] * s.z;
            sum[k] += textureLod(radiance, l, s.w).rgb * s.z;
        }
        weight += s.z;
    }
    // The bright texels, exactly: sum L_b D(h_b) (n.l_b) dOmega_b over the lobe's integral. Read straight from
    // the buffer, at an index that is the same in every lane: on lavapipe that is ~35% cheaper than staging
    // them through shared memory.
    const float a2 = p.alpha * p.alpha;
    vec3 extra[PF_BLOCK];
    for (uint k = 0u; k < PF_BLOCK; ++k) extra[k] = vec3(0.0);
    for (uint i = 0u; i < p.brightCount; ++i) {
        const vec4 dir = bright[i].direction;
        const vec3 lb = bright[i].radiance.rgb;  // (not "radiance": that is the sampler)
        for (uint k = 0u; k < PF_BLOCK; ++k) {
            const float c = dot(n[k], dir.xyz);
            const float d = 0.5 * (1.0 + c) * (a2 - 1.0) + 1.0;
            extra[k] += lb * (max(0.0, c) * dir.w / (d * d));
        }
    }
    for (uint k = 0u; k < PF_BLOCK; ++k) {
        const vec3 value = sum[k] * (1.0 / weight) + extra[k] * (a2 / (PI * p.lobeIntegral));
        const uint x = id.x * PF_BLOCK + k;
        if (x < p.size && id.y < p.size) imageStore(outLevel, ivec3(x, id.y, id.z), vec4(value, 1.0));
    }
}
