#version 460
// Forward pass vertex stage: world-space position, normal, tangent frame, both UV sets and the vertex colour.
#include "shared/frame.h"

layout(set = 0, binding = 0, std140) uniform FrameBlock { Frame frame; };
layout(push_constant, std430) uniform Push { DrawPush draw; };

layout(location = 0) in vec3 inPosition;
layout(location = 1) in vec3 inNormal;
layout(location = 2) in vec4 inTangent;
layout(location = 3) in vec2 inUv0;
layout(location = 4) in vec2 inUv1;
layout(location = 5) in vec4 inColor;

layout(location = 0) out vec3 outWorldPos;
layout(location = 1) out vec3 outNormal;
layout(location = 2) out vec4 outTangent;
layout(location = 3) out vec4 outUv;  // xy = TEXCOORD_0, zw = TEXCOORD_1
layout(location = 4) out vec4 outColor;
// The position again, which the debug views' fragment stage reads with centroid interpolation (forward.glsl).
layout(location = 5) out vec3 outWorldPosAgain;

void main() {
    const vec4 world = draw.world * vec4(inPosition, 1.0);
    const mat3 normalMatrix = mat3(draw.normal0.xyz, draw.normal1.xyz, draw.normal2.xyz);
    outWorldPos = world.xyz;
    outWorldPosAgain = world.xyz;
    outNormal = normalMatrix * inNormal;
    // Tangents transform with the model matrix (they lie in the surface); the sign flips with a mirror.
    const float mirror = (draw.flags & kDrawMirrored) != 0u ? -1.0 : 1.0;
    outTangent = vec4(mat3(draw.world) * inTangent.xyz, inTangent.w * mirror);
    outUv = vec4(inUv0, inUv1);
    outColor = inColor;
    gl_Position = frame.viewProj * world;
}
