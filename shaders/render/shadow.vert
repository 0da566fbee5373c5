#version 460
// Shadow pass vertex stage: world position into the light's clip space (frame.shadows[draw.shadowLayer]).
#include "shared/frame.h"

layout(set = 0, binding = 0, std140) uniform FrameBlock { Frame frame; };
layout(push_constant, std430) uniform Push { DrawPush draw; };

layout(location = 0) in vec3 inPosition;
layout(location = 3) in vec2 inUv0;
layout(location = 4) in vec2 inUv1;
layout(location = 5) in vec4 inColor;

layout(location = 0) out vec4 outUv;
layout(location = 1) out float outAlpha;

void main() {
    outUv = vec4(inUv0, inUv1);
    outAlpha = inColor.a;
    gl_Position = frame.shadows[draw.shadowLayer].viewProj * (draw.world * vec4(inPosition, 1.0));
}
