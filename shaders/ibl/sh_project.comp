#version 460
// Projects the radiance onto the 9 real SH basis functions (order Y00, Y1-1, Y10, Y11, Y2-2, Y2-1, Y20, Y21,
// Y22 with y, z, x, xy, yz, 3z^2-1, xz, x^2-y^2 as the project states them), weighting every source texel by
// its exact solid angle. Each group reduces its texels in shared memory and writes 9 partial sums.
#include "shared/ibl.h"
#include "lib/cube.glsl"

layout(local_size_x = PRISM_IBL_SH_GROUP) in;
layout(set = 0, binding = 0, rgba32f) uniform readonly image2DArray src;
layout(set = 0, binding = 1, std430) writeonly buffer Partials { vec4 partials[]; };
layout(set = 0, binding = 2, std430) readonly buffer Bright { BrightTexel bright[]; };
layout(push_constant, std430) uniform Push { ShParams p; };

shared vec3 reduce[PRISM_IBL_SH_GROUP][9];

void main() {
    const uint k = gl_GlobalInvocationID.x, lane = gl_LocalInvocationIndex;
    float basis[9];
    vec3 value = vec3(0.0);
    if (k < p.texelCount + p.brightCount) {
        vec3 d;
        if (k < p.texelCount) {
            const uint face = k / (p.srcSize * p.srcSize), r = k % (p.srcSize * p.srcSize);
            const uvec2 xy = uvec2(r % p.srcSize, r / p.srcSize);
            d = cubeTexelDirection(face, xy, p.srcSize);
            value = imageLoad(src, ivec3(xy, face)).rgb * cubeTexelSolidAngle(xy, p.srcSize);
        } else {
            const BrightTexel b = bright[k - p.texelCount];
            d = b.direction.xyz;
            value = b.radiance.rgb * b.direction.w;
        }
        basis[0] = 0.282095;
        basis[1] = 0.488603 * d.y;
        basis[2] = 0.488603 * d.z;
        basis[3] = 0.488603 * d.x;
        basis[4] = 1.092548 * d.x * d.y;
        basis[5] = 1.092548 * d.y * d.z;
        basis[6] = 0.315392 * (3.0 * d.z * d.z - 1.0);
        basis[7] = 1.092548 * d.x * d.z;
        basis[8] = 0.546274 * (d.x * d.x - d.y * d.y);
    } else {
        for (int i = 0; i < 9; ++i) basis[i] = 0.0;
    }
    for (int i = 0; i < 9; ++i) reduce[lane][i] = value * basis[i];
    barrier();
    for (uint stride = PRISM_IBL_SH_GROUP / 2u; stride > 0u; stride >>= 1u) {
        if (lane < stride)
            for (int i = 0; i < 9; ++i) reduce[lane][i] += reduce[lane + stride][i];
        barrier();
    }
    if (lane < 9u) partials[gl_WorkGroupID.x * 9u + lane] = vec4(reduce[0][lane], 0.0);
}
