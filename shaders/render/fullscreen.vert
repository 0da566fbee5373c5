#version 460
// One triangle covering the viewport. outNdc: NDC xy (Vulkan: y down, matching image rows).
layout(location = 0) out vec2 outNdc;

void main() {
    const vec2 p = vec2(float((gl_VertexIndex << 1) & 2), float(gl_VertexIndex & 2)) * 2.0 - 1.0;
    outNdc = p;
    gl_Position = vec4(p, 0.0, 1.0);
}
