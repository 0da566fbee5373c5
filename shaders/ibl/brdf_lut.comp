#version 460
// Split-sum BRDF LUT for the glTF BRDF (GGX D, height-correlated Smith V, Schlick F): the directional
// integral of f (n.l) is F0 * A + B. x = n.v, y = perceptual roughness, both at texel centres; written as rgba32f (r = A, g = B).
// Visible-normal importance sampling of h (Heitz 2018) with Hammersley points: pdf(l) = G1(v) D / (4 n.v) and
// f (n.l) = D V F (n.l) with V = G2 / (4 n.l n.v), so a sample weighs F G2 / G1(v) = F 4 V (n.l) (n.v) / G1(v),
// a bounded weight (<= 1): 1024 samples reach ~1e-3 even at grazing n.v, where sampling D alone needs ~16k.
// The Hammersley points and their sines and cosines are the same for every texel: the host tabulates them
// (see brdf_lut.comp in shared/ibl.h), and with v in the xz plane the rest of Heitz's construction reduces to
// a few lines.
#include "shared/ibl.h"
#include "lib/brdf.glsl"

layout(local_size_x = PRISM_IBL_GROUP, local_size_y = PRISM_IBL_GROUP) in;
layout(set = 0, binding = 0, rgba32f) uniform image2D lut;
layout(set = 0, binding = 1, std140) uniform Samples { vec4 samples[PRISM_IBL_MAX_SAMPLES]; };
layout(push_constant, std430) uniform Push { BrdfLutParams p; };

// Each invocation computes LUT_BLOCK texels along a row (n.v), sharing each sample's load and the loop.
#define LUT_BLOCK PRISM_IBL_LUT_BLOCK

void main() {
    const uvec2 id = gl_GlobalInvocationID.xy;
    if (id.x * LUT_BLOCK >= p.size || id.y >= p.size) return;
    const float roughness = (float(id.y) + 0.5) / float(p.size);
    const float alpha = roughness * roughness;
    vec3 v[LUT_BLOCK];
    vec2 vhs[LUT_BLOCK];
    float s[LUT_BLOCK], g1v[LUT_BLOCK], a[LUT_BLOCK], b[LUT_BLOCK];
    for (uint k = 0u; k < LUT_BLOCK; ++k) {
        const float nv = (float(min(id.x * LUT_BLOCK + k, p.size - 1u)) + 0.5) / float(p.size);
        v[k] = vec3(sqrt(1.0 - nv * nv), 0.0, nv);
        g1v[k] = 1.0 / smithG1Ggx(nv, alpha);
        // Heitz 2018, listing 1, for v = (v.x, 0, v.z): the stretched view vh = (hx, 0, hz), t1 = (0, 1, 0) and
        // t2 = cross(vh, t1) = (-hz, 0, hx).
        vhs[k] = normalize(vec2(alpha * v[k].x, v[k].z));
        s[k] = 0.5 * (1.0 + vhs[k].y);
        const ivec2 at = ivec2(min(id.x * LUT_BLOCK + k, p.size - 1u), id.y);
        const vec2 previous = p.first == 0u ? vec2(0.0) : imageLoad(lut, at).rg * float(p.totalCount);
        a[k] = previous.x;
        b[k] = previous.y;
    }
    for (uint i = 0u; i < p.sampleCount; ++i) {
        const vec4 q = samples[i];  // (p1, r sin phi, sqrt(1 - p1^2), unused)
        const float p1 = q.x;
        for (uint k = 0u; k < LUT_BLOCK; ++k) {
            const float p2 = (1.0 - s[k]) * q.z + s[k] * q.y;
            const float p3 = sqrt(max(0.0, 1.0 - p1 * p1 - p2 * p2));
            const vec3 nh = vec3(p3 * vhs[k].x - p2 * vhs[k].y, p1, p2 * vhs[k].x + p3 * vhs[k].y);
            const vec3 h = normalize(vec3(alpha * nh.x, alpha * nh.y, max(1e-6, nh.z)));
            const float vh = dot(v[k], h);
            const float nl = 2.0 * vh * h.z - v[k].z;  // (reflect(-v, h)).z
            const float g = nl > 0.0 && vh > 0.0
                                ? visibilitySmithGgxCorrelated(nl, v[k].z, alpha) * 4.0 * nl * v[k].z * g1v[k]
                                : 0.0;
            const float fc = schlickWeight(vh);
            a[k] += (1.0 - fc) * g;
            b[k] += fc * g;
        }
    }
    for (uint k = 0u; k < LUT_BLOCK; ++k)
        if (id.x * LUT_BLOCK + k < p.size)
            imageStore(lut, ivec2(id.x * LUT_BLOCK + k, id.y), vec4(a[k], b[k], 0.0, 0.0) / float(p.totalCount));
}
