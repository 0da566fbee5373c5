#version 460
// GGX-prefiltered radiance for one mip (split sum, n = v = r): LD(n) = sum L(l) (n.l) / sum (n.l) over GGX
// importance samples, each read from the radiance pyramid at the LOD its pdf and solid angle call for
// (filtered importance sampling, Krivanek & Colbert 2007). The host precomputes the tangent-space sample
// directions and LODs (the same for every texel, because n = v), so the loop is one fetch and one FMA.
#include "shared/ibl.h"
#include "lib/cube.glsl"

layout(local_size_x = PRISM_IBL_GROUP, local_size_y = PRISM_IBL_GROUP) in;
layout(set = 0, binding = 0) uniform samplerCube radiance;
layout(set = 0, binding = 1, rgba32f) uniform writeonly image2DArray outLevel;
layout(set = 0, binding = 2, std140) uniform Samples { vec4 samples[PRISM_IBL_MAX_SAMPLES]; };
layout(set = 0, binding = 3, std430) readonly buffer Bright { BrightTexel bright[]; };
layout(push_constant, std430) uniform Push { PrefilterParams p; };

void main() {
    const uvec3 id = gl_GlobalInvocationID;
    const bool inside = id.x < p.size && id.y < p.size;
    const vec3 n = cubeTexelDirection(id.z, min(id.xy, uvec2(p.size - 1u)), p.size);
    // Orthonormal basis around n without branches on the axis (Duff et al. 2017).
    const float sgn = n.z >= 0.0 ? 1.0 : -1.0;
    const float a = -1.0 / (sgn + n.z);
    const float b = n.x * n.y * a;
    const vec3 t = vec3(1.0 + sgn * n.x * n.x * a, sgn * b, -sgn * n.x);
    const vec3 bt = vec3(b, sgn + n.y * n.y * a, -n.y);
    vec3 sum = vec3(0.0);
    float weight = 0.0;
    for (uint i = 0u; i < p.sampleCount; ++i) {
        const vec4 s = samples[i];
        const vec3 l = t * s.x + bt * s.y + n * s.z;
        sum += textureLod(radiance, l, s.w).rgb * s.z;
        weight += s.z;
    }
    vec3 value = sum * (p.scale / weight);
    // The bright texels, exactly: sum L_b D(h_b) (n.l_b) dOmega_b over the lobe's integral. Read straight from
    // the buffer, at an index that is the same in every lane: on lavapipe that is ~35% cheaper than staging
    // them through shared memory.
    const float a2 = p.alpha * p.alpha;
    vec3 extra = vec3(0.0);
    for (uint i = 0u; i < p.brightCount; ++i) {
        const vec4 dir = bright[i].direction;
        const float c = dot(n, dir.xyz);
        const float d = 0.5 * (1.0 + c) * (a2 - 1.0) + 1.0;
        extra += bright[i].radiance.rgb * (max(0.0, c) * dir.w / (d * d));
    }
    value += extra * (a2 / (PI * p.lobeIntegral));
    if (inside) imageStore(outLevel, ivec3(id), vec4(value, 1.0));
}
