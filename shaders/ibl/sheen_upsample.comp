#version 460
// A sheen mip larger than its compute levels: the Charlie-prefiltered radiance is smooth on the scale of its lobe
// (a ring >= 15 degrees wide), so the mip is the bilinear lookup at each texel centre of the rest level (the
// environment without its bright texels) plus that of the finer bright level (the bright texels alone, whose LD
// is the lobe's own profile with its steep edge at 90 degrees). Both are exact convolutions at their texels
// (sheen_prefilter.comp); tests/ibl/sheen_test.cpp measures the sum against the brute-force ground truth.
// Seamless: a tap beyond a face edge is the texel of the neighbouring face that the point on the extended face
// plane projects into.
#include "shared/ibl.h"
#include "shared/sheen.h"
#include "lib/cube.glsl"

layout(local_size_x = PRISM_IBL_GROUP, local_size_y = PRISM_IBL_GROUP) in;
layout(set = 0, binding = 0, rgba32f) uniform readonly image2DArray rest;
layout(set = 0, binding = 1, rgba32f) uniform writeonly image2DArray outLevel;
layout(set = 0, binding = 2, rgba32f) uniform readonly image2DArray brightLevel;
layout(push_constant, std430) uniform Push { SheenUpsampleParams p; };

// Face and face coordinates (a, b) in [-1, 1] of a direction (the inverse of cubeDirection).
vec2 faceCoords(vec3 d, out uint face) {
    const vec3 m = abs(d);
    if (m.x >= m.y && m.x >= m.z) {
        face = d.x > 0.0 ? 0u : 1u;
        return d.x > 0.0 ? vec2(-d.z, -d.y) / m.x : vec2(d.z, -d.y) / m.x;
    }
    if (m.y >= m.z) {
        face = d.y > 0.0 ? 2u : 3u;
        return d.y > 0.0 ? vec2(d.x, d.z) / m.y : vec2(d.x, -d.z) / m.y;
    }
    face = d.z > 0.0 ? 4u : 5u;
    return d.z > 0.0 ? vec2(d.x, -d.y) / m.z : vec2(-d.x, -d.y) / m.z;
}

// Texel ij of a face of size n, or beyond an edge the neighbouring face's texel there: (face, i, j).
ivec3 wrap(uint face, ivec2 ij, int n) {
    if (ij.x < 0 || ij.y < 0 || ij.x >= n || ij.y >= n) {
        const vec2 ab = (vec2(ij) + 0.5) * (2.0 / float(n)) - 1.0;
        const vec2 st = (faceCoords(cubeDirection(face, ab.x, ab.y), face) + 1.0) * 0.5;
        ij = clamp(ivec2(st * float(n)), ivec2(0), ivec2(n - 1));
    }
    return ivec3(ij, face);
}

// Bilinear taps of a level of size n at this texel's centre: texel coordinates and weights.
void taps(uint n, out ivec2 i0, out vec2 f) {
    const vec2 x = (vec2(gl_GlobalInvocationID.xy) + 0.5) * (float(n) / float(p.size)) - 0.5;
    i0 = ivec2(floor(x));
    f = x - vec2(i0);
}

void main() {
    const uvec3 id = gl_GlobalInvocationID;
    if (id.x >= p.size || id.y >= p.size) return;
    ivec2 i0;
    vec2 f;
    taps(p.restSize, i0, f);
    const int nr = int(p.restSize);
    const vec3 r = mix(mix(imageLoad(rest, wrap(id.z, i0, nr)).rgb, imageLoad(rest, wrap(id.z, i0 + ivec2(1, 0), nr)).rgb, f.x),
                       mix(imageLoad(rest, wrap(id.z, i0 + ivec2(0, 1), nr)).rgb,
                           imageLoad(rest, wrap(id.z, i0 + ivec2(1, 1), nr)).rgb, f.x), f.y);
    taps(p.brightSize, i0, f);
    const int nb = int(p.brightSize);
    const vec3 b = mix(mix(imageLoad(brightLevel, wrap(id.z, i0, nb)).rgb,
                           imageLoad(brightLevel, wrap(id.z, i0 + ivec2(1, 0), nb)).rgb, f.x),
                       mix(imageLoad(brightLevel, wrap(id.z, i0 + ivec2(0, 1), nb)).rgb,
                           imageLoad(brightLevel, wrap(id.z, i0 + ivec2(1, 1), nb)).rgb, f.x), f.y);
    imageStore(outLevel, ivec3(id), vec4(r + b, 1.0));
}
