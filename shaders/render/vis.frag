#version 460
// Visibility pass, OPAQUE draws: each covered sample stores which triangle it sees, as the float 1 + the
// triangle's index among the frame's opaque and mask triangles (exact below 2^24; 0 = nothing). A float target,
// since lavapipe has no multisampled integer colour attachments. render/shade.glsl shades from it.
#include "shared/frame.h"

layout(push_constant, std430) uniform Push { DrawPush draw; };
layout(location = 0) out float outId;

void main() { outId = float(draw.firstTriangle + uint(gl_PrimitiveID) + 1u); }
