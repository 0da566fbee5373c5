#version 460
// Resamples the equirect environment into cube mip 0: the radiance cube (the source of every later pass) and
// mip 0 of the specular output, both float. A radiance
// texel averages k x k sub-samples over its area, so that small bright sources keep their energy at every
// level of the pyramid; specular mip 0 is the environment (roughness 0): looked up at the texel centre, or
// averaged over ks x ks lookups where a cube texel spans several source texels (shared/ibl.h).
// The radiance leaves out the bright texels (they are integrated exactly, see shared/ibl.h): the source marks
// them with alpha 0, and the lookups filter by hand so that one image gives both sums.
#include "shared/ibl.h"
#include "lib/cube.glsl"

layout(local_size_x = PRISM_IBL_GROUP, local_size_y = PRISM_IBL_GROUP) in;
layout(set = 0, binding = 0, rgba32f) uniform readonly image2D equirect;  // alpha 0: a bright texel
layout(set = 0, binding = 1, rgba32f) uniform writeonly image2DArray radiance;
layout(set = 0, binding = 2, rgba32f) uniform writeonly image2DArray specular;
layout(push_constant, std430) uniform Push { EquirectToCubeParams p; };

// The environment in direction d, rotated about +Y by the angle whose cosine and sine are c and s: a bilinear
// lookup as a LINEAR sampler with REPEAT in u and CLAMP_TO_EDGE in v makes it, of every texel or (rest) of
// those that are not bright.
vec3 lookup(vec3 d, float c, float s, bool rest) {
    const ivec2 size = imageSize(equirect);
    const vec2 x = equirectUv(rotateY(d, c, s)) * vec2(size) - 0.5;
    const vec2 x0 = floor(x), f = x - x0;
    int i0 = int(x0.x);
    if (i0 < 0) i0 += size.x;
    const int i1 = i0 + 1 < size.x ? i0 + 1 : 0;
    const int j0 = clamp(int(x0.y), 0, size.y - 1), j1 = clamp(int(x0.y) + 1, 0, size.y - 1);
    const vec4 t00 = imageLoad(equirect, ivec2(i0, j0)), t10 = imageLoad(equirect, ivec2(i1, j0));
    const vec4 t01 = imageLoad(equirect, ivec2(i0, j1)), t11 = imageLoad(equirect, ivec2(i1, j1));
    const vec4 m = rest ? vec4(t00.a, t10.a, t01.a, t11.a) : vec4(1.0);
    return mix(mix(t00.rgb * m.x, t10.rgb * m.y, f.x), mix(t01.rgb * m.z, t11.rgb * m.w, f.x), f.y);
}

void main() {
    const uvec3 id = gl_GlobalInvocationID;
    if (id.x >= p.size || id.y >= p.size) return;
    const float c = cos(p.rotation), s = sin(p.rotation);
    const uint k = p.subsamples;
    vec3 sum = vec3(0.0);
    for (uint j = 0u; j < k; ++j) {
        for (uint i = 0u; i < k; ++i) {
            const vec2 ab = (vec2(id.xy) + (vec2(i, j) + 0.5) / float(k)) * (2.0 / float(p.size)) - 1.0;
            sum += lookup(normalize(cubeDirection(id.z, ab.x, ab.y)), c, s, true);
        }
    }
    const uint ks = p.specularSubsamples;
    vec3 mirror = vec3(0.0);
    if (ks <= 1u) {
        mirror = lookup(cubeTexelDirection(id.z, id.xy, p.size), c, s, false);
    } else {
        for (uint j = 0u; j < ks; ++j)
            for (uint i = 0u; i < ks; ++i) {
                const vec2 ab = (vec2(id.xy) + (vec2(i, j) + 0.5) / float(ks)) * (2.0 / float(p.size)) - 1.0;
                mirror += lookup(normalize(cubeDirection(id.z, ab.x, ab.y)), c, s, false);
            }
        mirror *= 1.0 / float(ks * ks);
    }
    imageStore(specular, ivec3(id), vec4(mirror, 1.0));
    imageStore(radiance, ivec3(id), vec4(sum * (1.0 / float(k * k)), 1.0));
}
