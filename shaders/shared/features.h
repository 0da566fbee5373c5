// Shader variants of the surface shading (lib/surface.glsl in forward.frag and shade_N.comp): which features a
// pipeline keeps, as the specialization constant kSurfaceFeatures (constant_id 0). A clear bit says that no
// draw of the pipeline uses the feature, and its code is compiled out; a set bit keeps the code, which still
// tests the draw's material or the frame at run time. All bits set is the generic shader (the default value,
// which the debug views use). passes/surface_features.cpp picks the bits of each draw.
//
// Why: lavapipe runs a shader as SIMD lanes under masks, so both sides of every branch execute, uniform or not
// (renderer.h's findings). A texture slot the material leaves empty, a spot-light cone in a scene of suns or the
// irradiance cube beside SH9 cost every pixel as if they were used; on the default scene's spheres (no textures)
// the specialised forward pass takes ~30% less time than the generic one.
#ifndef PRISM_SHARED_FEATURES_H
#define PRISM_SHARED_FEATURES_H

#include "shared/glsl_cpp.h"

PRISM_GPU_BEGIN

// Bits 0..6: material texture slot s (kMaterialTexture*) may be present: 1u << s.
PRISM_CONST uint kFeatureTextures = 0x7fu;
PRISM_CONST uint kFeatureAlphaMask = 1u << 7;        // alpha mode MASK (the cutoff test)
PRISM_CONST uint kFeatureUnlit = 1u << 8;            // KHR_materials_unlit
// A normal map's frame: from vertex tangents, or from screen-space derivatives (draws without tangents).
PRISM_CONST uint kFeatureTangentFrame = 1u << 9;
PRISM_CONST uint kFeatureDerivedFrame = 1u << 10;
PRISM_CONST uint kFeatureVertexColor = 1u << 11;     // COLOR_0 other than white
PRISM_CONST uint kFeatureUv1 = 1u << 12;             // a texture slot reads TEXCOORD_1
PRISM_CONST uint kFeatureLocalLights = 1u << 13;     // point or spot lights (else directional only)
PRISM_CONST uint kFeatureShadows = 1u << 14;         // a light with a shadow map
// Diffuse image-based lighting: from SH9, or from the irradiance cube.
PRISM_CONST uint kFeatureShIrradiance = 1u << 15;
PRISM_CONST uint kFeatureIrradianceCube = 1u << 16;
PRISM_CONST uint kFeatureNormalInAlpha = 1u << 17;  // shared/material.h kMaterialNormalInAlpha
// The specular LOD from the frame's per-mip roughness table (a loop over it); clear: the table is prism-bake's
// roughness = mip / (mips - 1), and the LOD is roughness * (mips - 1).
PRISM_CONST uint kFeatureMipRoughnessTable = 1u << 18;
// A KHR_materials_specular colour that is not grey (factor or texture): the diffuse weight's 1 - max(F) term.
PRISM_CONST uint kFeatureSpecularColor = 1u << 19;
PRISM_CONST uint kFeatureAll = 0xfffffu;
// Bits 24..28: the frame's punctual light count plus one, so that the light loop has a constant trip count
// (unrolled: ~2 ms of a 1280x720 DamagedHelmet frame on lavapipe, against a loop over frame.counts.x); 0, as in
// kFeatureAll: the count is read from the frame.
PRISM_CONST uint kFeatureLightCountShift = 24u;
PRISM_CONST uint kFeatureLightCountMask = 0x1fu << 24;

PRISM_GPU_END

#endif  // PRISM_SHARED_FEATURES_H
