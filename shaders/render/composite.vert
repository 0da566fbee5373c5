#version 460
// The composite's full-screen triangle (render/composite.glsl; NDC y down, matching image rows). outSky: the view
// ray through the point, in the environment's frame, unnormalised (a cube lookup does
// not need unit length). It is linear across the screen, so the rasterizer interpolates it exactly: the
// view-space ray (x / P00, y / P11, -1) is affine in NDC (x, y) and a rotation keeps it so, and orthographic
// rays are all parallel. On lavapipe this saved ~3.5 ms of the composite at 1280x720 (DamagedHelmet) against
// unprojecting at every pixel.
#include "shared/frame.h"
#include "lib/cube.glsl"

layout(set = 0, binding = 0, std140) uniform FrameBlock { Frame frame; };

layout(location = 0) out vec3 outSky;

void main() {
    const vec2 p = vec2(float((gl_VertexIndex << 1) & 2), float(gl_VertexIndex & 2)) * 2.0 - 1.0;
    // The view-space ray through the NDC point from the projection's scale alone (scene::projectionMatrix is
    // symmetric: x_ndc = P00 x / -z), turned into the world by the view's rotation. Unprojecting a point near the
    // eye and subtracting the eye had lost the direction to float rounding for a small near plane or a camera
    // far from the origin (Analytic.TheSkyDependsOnTheViewDirectionAlone).
    vec3 d;
    if (frame.cameraPos.w > 0.5) {
        const vec3 view = vec3(p.x / frame.proj[0][0], p.y / frame.proj[1][1], -1.0);
        d = transpose(mat3(frame.view)) * view;
    } else {
        d = frame.cameraDir.xyz;
    }
    outSky = rotateY(d, frame.env.y, frame.env.z);
    gl_Position = vec4(p, 0.0, 1.0);
}
