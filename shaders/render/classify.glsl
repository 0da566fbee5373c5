// The visibility path's classify pass: every pixel of a draw's screen rectangle with a sample of the draw goes
// to the draw's list A, with the mask of those samples, so that the shade pass runs on exactly those pixels
// (on lavapipe no branch skips work: a pixel of the rectangle without the draw would cost a whole shade).
#include "shared/frame.h"

layout(local_size_x = 8, local_size_y = 8) in;
layout(set = 0, binding = 16, std140) uniform DrawBlock { VisDraw dr; };
layout(push_constant, std430) uniform Push { VisPush p; };

#include "render/vis_lists.glsl"

void main() {
    const uvec2 local = gl_GlobalInvocationID.xy;
    const uvec2 px = p.rect.xy + min(local, p.rect.zw - 1u);
    uint mask = 0u;
    [[unroll]] for (uint s = 0u; s < S; ++s)
        if (ofDraw(sampleId(ivec2(px), s))) mask |= 1u << s;
    append(all(lessThan(local, p.rect.zw)) && mask != 0u, px, mask);
}
