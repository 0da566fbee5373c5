// The forward renderer's GPU interface, shared by renderer/passes (C++) and shaders/render/* (GLSL): the
// per-frame uniform block, per-draw push constants and the binding numbers of set 0 (a push-descriptor set).
#ifndef PRISM_SHARED_FRAME_H
#define PRISM_SHARED_FRAME_H

#include "shared/glsl_cpp.h"

#define PRISM_MAX_LIGHTS 16   // punctual lights per frame (the rest are dropped with a warning)
#define PRISM_MAX_SHADOWS 4   // shadow-casting lights per frame (layers of the shadow map array)
#define PRISM_MAX_SPECULAR_MIPS 16

PRISM_GPU_BEGIN

// Set 0 bindings of forward.frag / forward.vert.
PRISM_CONST uint kBindingFrame = 0u;            // uniform Frame
PRISM_CONST uint kBindingMaterial = 1u;         // uniform Material (shared/material.h), one record
PRISM_CONST uint kBindingMaterialTextures = 2u; // sampler2D[kMaterialTextureCount], one per material slot
PRISM_CONST uint kBindingIrradiance = 9u;       // samplerCube E/pi
PRISM_CONST uint kBindingSpecular = 10u;        // samplerCube GGX-prefiltered radiance, roughness per mip
PRISM_CONST uint kBindingBrdfLut = 11u;         // sampler2D split-sum (A, B)
PRISM_CONST uint kBindingShadowMap = 12u;       // sampler2DArrayShadow, one layer per shadow caster

// Visibility path (render/vis*.frag, render/shade.glsl): set 0 of the shade pass adds these to the forward
// pass's bindings 0..2 and 9..12 (binding 1 is the material of the dispatch's draw).
PRISM_CONST uint kBindingVisIds = 13u;       // sampler2D(MS) R32_SFLOAT: 1 + the triangle's index in the frame
PRISM_CONST uint kBindingVisDepth = 14u;     // sampler2D(MS) the visibility pass's depth
PRISM_CONST uint kBindingVisOut = 15u;       // image2D rgba16f: the resolved, premultiplied radiance
PRISM_CONST uint kBindingVisDraw = 16u;      // uniform VisDraw: the dispatch's draw
PRISM_CONST uint kBindingVertices = 17u;     // scene::Vertex[] as R32G32_SFLOAT texels (kVertexTexels each)
PRISM_CONST uint kBindingIndices = 18u;      // R32_UINT texels (relative to each draw's vertexOffset)
PRISM_CONST uint kBindingVisWork = 19u;      // VisListHeader[2 x draws], then uvec2 entries (pixel, sample mask)
// scene::Vertex in float pairs: position.xy | position.z normal.x | normal.yz | tangent.xy | tangent.zw | uv0 |
// uv1 | colour.rg | colour.ba.
PRISM_CONST uint kVertexTexels = 9u;

// Light.direction.w: type (scene::LightType).
PRISM_CONST uint kLightDirectional = 0u;
PRISM_CONST uint kLightPoint = 1u;
PRISM_CONST uint kLightSpot = 2u;

struct Light {
    vec4 position;   // xyz world position, w = range (0: infinite)
    vec4 direction;  // xyz unit direction the light travels, w = type
    vec4 color;      // rgb = colour * intensity (lux or candela), w = shadow layer (-1: none)
    vec4 spot;       // x = cone scale 1/(cos inner - cos outer), y = offset -cos outer * scale (KHR formula)
};

struct Shadow {
    mat4 viewProj;  // world -> light clip space (reversed-Z: the caster nearest the light has the largest depth)
    // x = 1 / layer size, y = normal offset (world units per texel), z = PCF tap offset (texels), w = the share
    // of the layer's side that holds the map (its top-left square; 1 but for a moving view's coarser shadows)
    vec4 params;
};

// Frame.flags bits.
PRISM_CONST uint kFrameIbl = 1u;           // image-based lighting on
PRISM_CONST uint kFrameShIrradiance = 2u;  // diffuse from SH9 instead of the irradiance cube

// Frame.counts.y: debug view.
PRISM_CONST uint kDebugNone = 0u;
PRISM_CONST uint kDebugBaseColor = 1u;
PRISM_CONST uint kDebugNormal = 2u;
PRISM_CONST uint kDebugRoughness = 3u;
PRISM_CONST uint kDebugMetallic = 4u;
PRISM_CONST uint kDebugOcclusion = 5u;
PRISM_CONST uint kDebugEmissive = 6u;
PRISM_CONST uint kDebugDepth = 7u;        // distance from the eye plane (view-space -z), world units
PRISM_CONST uint kDebugWorldNormal = 8u;  // the shading normal, world space, unencoded (-1..1)
PRISM_CONST uint kDebugTangentNormal = 9u;  // the normal-map texel as stored (tangent space, 0..1); flat: (0.5, 0.5, 1)
PRISM_CONST uint kDebugIblOnly = 10u;       // shaded with the environment only (no punctual lights, no emission)
PRISM_CONST uint kDebugDirectOnly = 11u;    // shaded with the punctual lights only (no environment, no emission)
PRISM_CONST uint kDebugShadow = 12u;        // the shadow-map lookups: the product of every shadowed light's
                                            // visibility (1 lit, 0 in shadow), white without shadowed lights
PRISM_CONST uint kDebugViewCount = 13u;

struct Frame {
    mat4 view;
    mat4 proj;
    mat4 viewProj;
    vec4 cameraPos;    // xyz world position; w = 1 for perspective, 0 for orthographic
    vec4 cameraDir;    // xyz forward (orthographic view direction)
    vec4 env;          // x intensity, y cos(rotation), z sin(rotation), w specular mip count
    vec4 background;   // rgb colour (linear, before exposure), w = blur LOD (skybox)
    uvec4 counts;      // x lights, y debug view, z flags (kFrame*), w background kind (scene::BackgroundKind)
    vec4 viewport;     // width, height, 1/width, 1/height
    // x: 2^EV, applied where radiance is shaded (pre-exposure), so the half-float targets hold what the EXR
    // gets: an environment past half's 65504 under a negative EV is not lost to infinity. y: the largest value
    // the radiance targets hold (65504 for RGBA16F, FLT_MAX for RGBA32F), where shaded radiance saturates. zw
    // unused.
    vec4 exposure;
    // The depth debug view's display range (render/composite.glsl): x the nearest, y the farthest view depth
    // of the draws' bounding boxes inside the view frustum (passes/frame_data.cpp). zw unused.
    vec4 depthRange;
    vec4 sh9[9];       // E/pi SH coefficients (rgb)
    vec4 mipRoughness[PRISM_MAX_SPECULAR_MIPS / 4];  // roughness of specular mip m in component m % 4 of [m / 4]
    Light lights[PRISM_MAX_LIGHTS];
    Shadow shadows[PRISM_MAX_SHADOWS];
};

// Per-draw push constants (128 bytes, the guaranteed minimum).
struct DrawPush {
    mat4 world;
    vec4 normal0, normal1, normal2;  // columns of the normal matrix (inverse transpose of world's 3x3)
    uint flags;                      // kDraw* bits
    uint shadowLayer;                // shadow pass: which Shadow to use
    uint firstTriangle;              // visibility pass: the draw's first triangle in the frame less firstIndex / 3
    int vertexOffset;                // visibility pass: added to the indices (render/vis_vertex.glsl pulls vertices)
};

// One opaque or mask draw of the visibility path: what the shade pass needs to rebuild its triangles from the
// ids the visibility pass stored. One record per draw in a uniform buffer, bound as a range per dispatch.
struct VisDraw {
    mat4 world;
    vec4 normal0, normal1, normal2;  // columns of the normal matrix
    uvec4 geometry;  // x first index, y vertex offset (int bits), z first triangle of the frame, w triangles
    uvec4 flags;     // x kDraw* flags, yzw unused
};

// The shade pass's work lists (binding kBindingVisWork): for each draw, list A holds the pixels with samples of
// the draw (render/classify), list B those that still have samples after the first shade. Headers first (two
// per draw, A then B: an indirect dispatch's group count and the entry count), then the entries.
struct VisListHeader {
    uint groupsX, groupsY, groupsZ;  // VkDispatchIndirectCommand: ceil(count / 64), 1, 1
    uint count;
};

// Push constants of the classify and shade dispatches of one draw.
struct VisPush {
    uvec4 rect;        // classify: the draw's screen rectangle x0, y0, width, height in pixels
    uint inList;       // shade: the header of the list it reads
    uint outList;      // the header of the list it appends to
    uint inBase;       // first entry of the input list (uvec2 entries after the headers)
    uint outBase;      // first entry of the output list
    uint capacity;     // entries each list of this draw holds (the rectangle's pixels)
    uint maxClusters;  // shade: surfaces shaded per pixel before the pixel goes to the output list
    uint headerCount;  // VisListHeaders before the entries (2 x draws)
    uint pad0;
};

PRISM_CONST uint kDrawHasTangents = 1u;   // vertex tangents are valid (else: per-pixel frame from derivatives)
PRISM_CONST uint kDrawMirrored = 2u;      // det(world) < 0

// TonemapPush.mapper for the depth debug view: not a tone curve but its display mapping (render/composite.glsl).
PRISM_CONST uint kCompositeDepthView = 0x100u;

// Composite pass (render/composite.glsl): set 0 = {0: Frame, 1: sampler2D resolved HDR, 10: specular cube}.
struct TonemapPush {
    uint mapper;  // shared/tonemap.h kTone*
    uint pad0, pad1, pad2;
};

PRISM_GPU_END

#ifdef __cplusplus
static_assert(sizeof(prism::gpu::Light) == 64);
static_assert(sizeof(prism::gpu::Shadow) == 80);
static_assert(sizeof(prism::gpu::DrawPush) == 128);
static_assert(sizeof(prism::gpu::VisDraw) == 144);
static_assert(sizeof(prism::gpu::VisListHeader) == 16);
static_assert(sizeof(prism::gpu::VisPush) == 48);
static_assert(sizeof(prism::gpu::Frame) % 16 == 0);
#endif

#endif  // PRISM_SHARED_FRAME_H
