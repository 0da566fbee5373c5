// Tone mappers and the sRGB encode, written once for GLSL (render/tonemap.comp) and C++ (tests compare the GPU
// output with these very functions, and check them against published values). Input: scene-linear Rec.709
// radiance with the exposure already applied; output: display-linear [0,1] (sRGB-encode afterwards).
//   aces             three.js's ACESFilmicToneMapping exactly (Stephen Hill's RRT+ODT fit, with three.js's 1/0.6
//                    input scale for brighter viewing environments)
//   khronos-neutral  Khronos PBR Neutral (the reference GLSL of the Khronos spec)
//   agx              three.js's AgX (Troy Sobotka's AgX base, Filament's fit, no look)
//   reinhard         x / (1 + x) per channel (three.js's ReinhardToneMapping at exposure 1)
//   none             clamp to [0, 1]
#ifndef PRISM_SHARED_TONEMAP_H
#define PRISM_SHARED_TONEMAP_H

#include "shared/glsl_cpp.h"

PRISM_GPU_BEGIN

PRISM_CONST uint kToneAces = 0u;
PRISM_CONST uint kToneKhronosNeutral = 1u;
PRISM_CONST uint kToneAgx = 2u;
PRISM_CONST uint kToneReinhard = 3u;
PRISM_CONST uint kToneNone = 4u;

PRISM_INLINE vec3 saturate3(vec3 c) { return clamp(c, vec3(0.0f), vec3(1.0f)); }

PRISM_INLINE vec3 acesRrtOdtFit(vec3 v) {
    vec3 a = v * (v + 0.0245786f) - 0.000090537f;
    vec3 b = v * (0.983729f * v + 0.4329510f) + 0.238081f;
    return a / b;
}

PRISM_INLINE vec3 toneAces(vec3 color) {
    // sRGB => XYZ => D65_2_D60 => AP1 => RRT_SAT (columns)
    mat3 inputMat = mat3(vec3(0.59719f, 0.07600f, 0.02840f), vec3(0.35458f, 0.90834f, 0.13383f),
                         vec3(0.04823f, 0.01566f, 0.83777f));
    // ODT_SAT => XYZ => D60_2_D65 => sRGB (columns)
    mat3 outputMat = mat3(vec3(1.60475f, -0.10208f, -0.00327f), vec3(-0.53108f, 1.10813f, -0.07276f),
                          vec3(-0.07367f, -0.00605f, 1.07602f));
    color = color * (1.0f / 0.6f);
    color = inputMat * color;
    color = acesRrtOdtFit(color);
    color = outputMat * color;
    return saturate3(color);
}

PRISM_INLINE vec3 toneKhronosNeutral(vec3 color) {
    float startCompression = 0.8f - 0.04f;
    float desaturation = 0.15f;
    float x = min(color.x, min(color.y, color.z));
    float offset = x < 0.08f ? x - 6.25f * x * x : 0.04f;
    color = color - offset;
    float peak = max(color.x, max(color.y, color.z));
    if (peak < startCompression) return color;
    float d = 1.0f - startCompression;
    float newPeak = 1.0f - d * d / (peak + d - startCompression);
    color = color * (newPeak / peak);
    float g = 1.0f - 1.0f / (desaturation * (peak - newPeak) + 1.0f);
    return mix(color, vec3(newPeak), g);
}

PRISM_INLINE vec3 agxContrastApprox(vec3 x) {
    vec3 x2 = x * x;
    vec3 x4 = x2 * x2;
    return 15.5f * x4 * x2 - 40.14f * x4 * x + 31.96f * x4 - 6.868f * x2 * x + 0.4298f * x2 + 0.1191f * x -
           0.00232f;
}

PRISM_INLINE vec3 toneAgx(vec3 color) {
    mat3 rec2020ToSrgb = mat3(vec3(1.6605f, -0.1246f, -0.0182f), vec3(-0.5876f, 1.1329f, -0.1006f),
                              vec3(-0.0728f, -0.0083f, 1.1187f));
    mat3 srgbToRec2020 = mat3(vec3(0.6274f, 0.0691f, 0.0164f), vec3(0.3293f, 0.9195f, 0.0880f),
                              vec3(0.0433f, 0.0113f, 0.8956f));
    mat3 inset = mat3(vec3(0.856627153315983f, 0.137318972929847f, 0.11189821299995f),
                      vec3(0.0951212405381588f, 0.761241990602591f, 0.0767994186031903f),
                      vec3(0.0482516061458583f, 0.101439036467562f, 0.811302368396859f));
    mat3 outset = mat3(vec3(1.1271005818144368f, -0.1413297634984383f, -0.14132976349843826f),
                       vec3(-0.11060664309660323f, 1.157823702216272f, -0.11060664309660294f),
                       vec3(-0.016493938717834573f, -0.016493938717834257f, 1.2519364065950405f));
    float minEv = -12.47393f;  // log2(2^-10 * 0.18)
    float maxEv = 4.026069f;   // log2(2^6.5 * 0.18)
    color = srgbToRec2020 * color;
    color = inset * color;
    color = max(color, vec3(1e-10f));
    color = log2(color);
    color = (color - minEv) / (maxEv - minEv);
    color = saturate3(color);
    color = agxContrastApprox(color);
    color = outset * color;
    color = pow(max(vec3(0.0f), color), vec3(2.2f));
    color = rec2020ToSrgb * color;
    return saturate3(color);
}

PRISM_INLINE vec3 toneReinhard(vec3 color) { return saturate3(color / (vec3(1.0f) + color)); }

PRISM_INLINE vec3 toneMap(vec3 color, uint mapper) {
    color = max(color, vec3(0.0f));
    if (mapper == kToneAces) return toneAces(color);
    if (mapper == kToneKhronosNeutral) return saturate3(toneKhronosNeutral(color));
    if (mapper == kToneAgx) return toneAgx(color);
    if (mapper == kToneReinhard) return toneReinhard(color);
    return saturate3(color);
}

// IEC 61966-2-1 sRGB encode of one display-linear value in [0, 1].
PRISM_INLINE float srgbEncode(float c) {
    return c <= 0.0031308f ? 12.92f * c : 1.055f * pow(c, 1.0f / 2.4f) - 0.055f;
}

PRISM_GPU_END

#endif  // PRISM_SHARED_TONEMAP_H
