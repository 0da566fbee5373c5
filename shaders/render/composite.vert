#version 460
// The composite's full-screen triangle (render/composite.glsl; NDC y down, matching image rows). outSky: the view
// ray through the point, in the environment's frame, unnormalised (a cube lookup does
// not need unit length). It is linear across the screen, so the rasterizer interpolates it exactly: the
// inverse view-projection maps NDC (x, y) at a fixed depth to homogeneous points whose w does not depend on
// x and y (a perspective divide by depth alone), and orthographic rays are all parallel. On lavapipe this saved
// ~3.5 ms of the composite at 1280x720 (DamagedHelmet) against unprojecting at every pixel.
#include "shared/frame.h"
#include "lib/cube.glsl"

layout(set = 0, binding = 0, std140) uniform FrameBlock { Frame frame; };

layout(location = 0) out vec3 outSky;

void main() {
    const vec2 p = vec2(float((gl_VertexIndex << 1) & 2), float(gl_VertexIndex & 2)) * 2.0 - 1.0;
    // A point at small depth (depth 0 is at infinity for an infinite perspective projection), seen from the eye.
    vec3 d;
    if (frame.cameraPos.w > 0.5) {
        const vec4 q = frame.invViewProj * vec4(p, 1e-3, 1.0);
        d = q.xyz / q.w - frame.cameraPos.xyz;
    } else {
        d = frame.cameraDir.xyz;
    }
    outSky = rotateY(d, frame.env.y, frame.env.z);
    gl_Position = vec4(p, 0.0, 1.0);
}
