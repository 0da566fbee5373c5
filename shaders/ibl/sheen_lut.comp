#version 460
// The sheen LUT: x = n.v, y = sheen roughness, both at texel centres; alpha = max(roughness^2, minAlpha).
//   r = DFG = integral of D V_Ashikhmin (n.l) dl: the split-sum scale of the Charlie-prefiltered radiance
//       (sheen has no Fresnel, so the whole directional integral factors out: sheen = sheenColor * LD * r)
//   g = E   = integral of D V_Charlie (n.l) dl: the directional albedo of KHR_materials_sheen's BRDF
//       (Estevez-Kulla visibility), for the albedo scaling of the base layer, 1 - max3(sheenColor) E(n.v)
// A deterministic product quadrature over l, no sampling: Gauss-Legendre in theta_l (the integrand is smooth
// in l for alpha >= 0.07, so the rule converges fast) times the midpoint rule in phi_l over [0, pi] (the
// integrand is even and periodic in phi, where the midpoint rule is spectrally accurate). Nodes from the host.
#include "shared/ibl.h"
#include "shared/sheen.h"
#include "lib/sheen.glsl"

layout(local_size_x = PRISM_IBL_GROUP, local_size_y = PRISM_IBL_GROUP) in;
layout(set = 0, binding = 0, rgba32f) uniform writeonly image2D lut;
// theta nodes: (cos, sin, weight including sin and both dphi and the factor 2 of the phi symmetry, 0);
// then phi nodes: (cos, sin, 0, 0).
layout(set = 0, binding = 1, std140) uniform Nodes { vec4 nodes[PRISM_SHEEN_LUT_THETA + PRISM_SHEEN_LUT_PHI]; };
layout(push_constant, std430) uniform Push { SheenLutParams p; };

void main() {
    const uvec2 id = gl_GlobalInvocationID.xy;
    if (id.x >= p.size || id.y >= p.size) return;
    const float nv = (float(id.x) + 0.5) / float(p.size);
    const float roughness = (float(id.y) + 0.5) / float(p.size);
    const float alpha = max(roughness * roughness, p.minAlpha);
    const vec3 v = vec3(sqrt(1.0 - nv * nv), 0.0, nv);
    const float lambdaV = sheenLambda(nv, alpha);
    float dfg = 0.0, e = 0.0;
    for (uint i = 0u; i < PRISM_SHEEN_LUT_THETA; ++i) {
        const vec4 t = nodes[i];
        const float nl = t.x;
        const float vAsh = sheenVisibilityAshikhmin(nl, nv);
        const float vCharlie = 1.0 / ((1.0 + lambdaV + sheenLambda(nl, alpha)) * (4.0 * nv * nl));
        float ring = 0.0;
        for (uint j = 0u; j < PRISM_SHEEN_LUT_PHI; ++j) {
            const vec4 f = nodes[PRISM_SHEEN_LUT_THETA + j];
            const vec3 h = normalize(v + vec3(t.y * f.x, t.y * f.y, nl));
            ring += charlieD(h.z, alpha);
        }
        ring *= nl * t.z;
        dfg += ring * vAsh;
        e += ring * vCharlie;
    }
    imageStore(lut, ivec2(id), vec4(dfg, e, 0.0, 0.0));
}
