#version 460
// Visibility pass, OPAQUE draws: each covered sample stores which triangle it sees, as the float 1 + the
// triangle's index among the frame's opaque and mask triangles (exact below 2^24; 0 = nothing). A float target,
// since lavapipe has no multisampled integer colour attachments. render/shade.glsl shades from it.
#include "shared/frame.h"

layout(location = 0) flat in uint inId;  // render/vis_vertex.glsl
layout(location = 0) out float outId;

void main() { outId = float(inId); }
