// Shading for the forward pass: the glTF 2.0 reference BRDF (Appendix B) with KHR_materials_ior/specular,
// punctual lights (KHR_lights_punctual falloff), split-sum IBL with multiple-scattering energy compensation
// (Fdez-Aguera 2019) and specular occlusion (Lagarde & de Rousiers 2014).
#ifndef PRISM_LIB_PBR_GLSL
#define PRISM_LIB_PBR_GLSL

#include "lib/brdf.glsl"

struct Surface {
    vec3 n;          // shading normal (unit, facing the viewer's side)
    vec3 v;          // to the viewer (unit)
    vec3 cDiff;      // diffuse colour: base colour * (1 - metallic)
    vec3 f0, f90;    // Fresnel at normal and grazing incidence
    float roughness; // perceptual
    float alpha;     // roughness^2
    float specularWeight;  // KHR_materials_specular factor on the dielectric lobe
    // The dielectric lobe alone (KHR_materials_specular): its F0 (the IOR's, times the specular colour) and its
    // factor, for the diffuse weight below.
    vec3 dielectricF0;
    float dielectricWeight;
    bool colouredSpecular;  // false: dielectricF0 is grey (no loss below); a specialisation constant
};

vec3 fresnelSchlick(vec3 f0, vec3 f90, float vh) { return f0 + (f90 - f0) * schlickWeight(vh); }

float maxComponent(vec3 c) { return max(c.r, max(c.g, c.b)); }

// What the diffuse lobe loses to the dielectric Fresnel `fd` beyond Appendix B's per-channel 1 - F:
// KHR_materials_specular weights the base by 1 - max_value(fresnel) ("to avoid inverse colors": a red-tinted
// specular colour had left the diffuse red-shifted, +26% red under a [0.2, 1, 1] colour). Zero for a grey fd,
// so a material without a specular colour keeps Appendix B's weighting exactly, intermediate metallic included.
vec3 colouredFresnelLoss(vec3 fd) { return vec3(maxComponent(fd)) - fd; }

// BRDF * n.l for one light of irradiance `e` (at normal incidence) arriving from unit direction l.
// `msScale` is the multiple-scattering compensation of the specular lobe, 1 + f0 (1 / Ess - 1) (Filament).
vec3 shadePunctual(Surface s, vec3 l, vec3 e, vec3 msScale) {
    const float nl = clamp(dot(s.n, l), 0.0, 1.0);
    if (nl <= 0.0) return vec3(0.0);
    const vec3 h = normalize(l + s.v);
    const float nv = clamp(abs(dot(s.n, s.v)), 1e-4, 1.0);
    const float nh = clamp(dot(s.n, h), 0.0, 1.0);
    const float vh = clamp(dot(s.v, h), 0.0, 1.0);
    const float w = schlickWeight(vh);
    const vec3 f = s.f0 + (s.f90 - s.f0) * w;
    vec3 diffuseWeight = 1.0 - s.specularWeight * f;
    if (s.colouredSpecular)
        diffuseWeight -= colouredFresnelLoss(s.dielectricWeight * (s.dielectricF0 + (1.0 - s.dielectricF0) * w));
    const vec3 diffuse = diffuseWeight * s.cDiff * 0.31830988618379067;
    const vec3 specular = s.specularWeight * f * distributionGgx(nh, s.alpha) *
                          visibilitySmithGgxCorrelated(nl, nv, s.alpha) * msScale;
    return (diffuse + specular) * e * nl;
}

// KHR_lights_punctual's recommended falloff: max(min(1 - (d/range)^4, 1), 0) / d^2. The window is not squared
// (as Frostbite's and UE4's are): the extension asks for inverse square "as closely as possible" within the range,
// and its squared form had been 3x too dark at 0.8 of the range.
float rangeAttenuation(float d, float range) {
    const float invSq = 1.0 / max(d * d, 1e-8);
    if (range <= 0.0) return invSq;
    const float r = d / range;
    return clamp(1.0 - r * r * r * r, 0.0, 1.0) * invSq;
}

// Lagarde & de Rousiers 2014 (Moving Frostbite to PBR), specular occlusion from ambient occlusion.
float specularOcclusion(float nv, float ao, float roughness) {
    return clamp(pow(nv + ao, exp2(-16.0 * roughness - 1.0)) - 1.0 + ao, 0.0, 1.0);
}

#endif
