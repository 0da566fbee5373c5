#version 460
// One level of the radiance pyramid: each texel is the mean of the 2x2 texels above it, per face (filtered
// importance sampling reads these levels as pre-integrated radiance).
#include "shared/ibl.h"

layout(local_size_x = PRISM_IBL_GROUP, local_size_y = PRISM_IBL_GROUP) in;
layout(set = 0, binding = 0, rgba32f) uniform readonly image2DArray src;
layout(set = 0, binding = 1, rgba32f) uniform writeonly image2DArray dst;
layout(push_constant, std430) uniform Push { DownsampleParams p; };

void main() {
    const uvec3 id = gl_GlobalInvocationID;
    if (id.x >= p.dstSize || id.y >= p.dstSize) return;
    const ivec2 s = ivec2(id.xy) * 2;
    const int f = int(id.z);
    const vec4 sum = imageLoad(src, ivec3(s, f)) + imageLoad(src, ivec3(s + ivec2(1, 0), f)) +
                     imageLoad(src, ivec3(s + ivec2(0, 1), f)) + imageLoad(src, ivec3(s + ivec2(1, 1), f));
    imageStore(dst, ivec3(id), sum * 0.25);
}
