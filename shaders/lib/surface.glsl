// The surface shading of the forward pass and of the visibility path's shade pass (render/shade.glsl): a glTF
// 2.0 metallic-roughness material under the punctual lights (with their shadow maps) and the environment. It
// declares what it reads at the set 0 bindings of shared/frame.h (the renderer's bindSurface fills them); the
// includer defines PRISM_EXPLICIT_GRADIENTS when it has no implicit derivatives (compute): textures are then
// sampled with the gradients of SurfaceInput. The specialization constant
// kSurfaceFeatures (constant_id 0 of the includer) compiles out what the pipeline's draws do not use.
#ifndef PRISM_LIB_SURFACE_GLSL
#define PRISM_LIB_SURFACE_GLSL

#include "shared/features.h"
#include "shared/frame.h"
#include "shared/material.h"
#include "lib/cube.glsl"
#include "lib/pbr.glsl"

// Set 0, numbered as shared/frame.h's kBinding* constants.
layout(set = 0, binding = 0, std140) uniform FrameBlock { Frame frame; };
layout(set = 0, binding = 1, std140) uniform MaterialBlock { Material material; };
layout(set = 0, binding = 2) uniform sampler2D materialTextures[kMaterialTextureCount];
layout(set = 0, binding = 9) uniform samplerCube irradianceMap;
layout(set = 0, binding = 10) uniform samplerCube specularMap;
layout(set = 0, binding = 11) uniform sampler2D brdfLut;
layout(set = 0, binding = 12) uniform sampler2DArrayShadow shadowMaps;

layout(constant_id = 0) const uint kSurfaceFeatures = kFeatureAll;

// The pipeline keeps the feature's code (shared/features.h); a constant after specialization.
bool feature(uint bit) { return (kSurfaceFeatures & bit) != 0u; }

// The punctual lights: the count the pipeline is specialised to, else the frame's.
uint frameLightCount() {
    const uint specialised = (kSurfaceFeatures & kFeatureLightCountMask) >> kFeatureLightCountShift;
    return specialised != 0u ? specialised - 1u : frame.counts.x;
}

// What the rasterizer (or the visibility path's triangle fetch) gives one shading point.
struct SurfaceInput {
    vec3 worldPos;
    vec3 normal;    // interpolated world normal (not normalised)
    vec4 tangent;   // world tangent, w = bitangent sign (mirror included)
    vec4 uv;        // xy = TEXCOORD_0, zw = TEXCOORD_1
    vec4 color;     // vertex colour
    bool frontFacing;
    bool hasTangents;
    vec3 dpdx, dpdy;    // world position per pixel step in x and y
    vec4 duvdx, duvdy;  // both uv sets per pixel step
#ifdef PRISM_DEBUG_VIEWS
    vec3 coveredPos;    // worldPos at a sample the surface covers (the depth view)
#endif
};

bool hasTexture(Material material, uint slot) {
    return feature(1u << slot) && (material.flags.z & (1u << slot)) != 0u;
}

// The normal map is in the base colour and metallic-roughness texels' alpha (shared/material.h).
bool normalInAlpha(Material material) {
    return feature(kFeatureNormalInAlpha) && (material.flags.y & kMaterialNormalInAlpha) != 0u;
}

// TEXCOORD_1 where the slot reads it (and the pipeline keeps the second set).
bool slotUsesUv1(Material material, uint slot) { return feature(kFeatureUv1) && material.uv[2u * slot].w > 0.5; }

// KHR_texture_transform of the slot applied to its texCoord set.
vec2 slotUv(Material material, SurfaceInput si, uint slot) {
    const vec4 r0 = material.uv[2u * slot], r1 = material.uv[2u * slot + 1u];
    const vec2 uv = slotUsesUv1(material, slot) ? si.uv.zw : si.uv.xy;
    return vec2(dot(r0.xy, uv) + r0.z, dot(r1.xy, uv) + r1.z);
}

// The slot's uv per pixel step (dx: xy, dy: zw): the linear part of its transform applied to its set's steps.
vec4 slotUvGradients(Material material, SurfaceInput si, uint slot) {
    const vec4 r0 = material.uv[2u * slot], r1 = material.uv[2u * slot + 1u];
    const bool uv1 = slotUsesUv1(material, slot);
    const vec2 dx = uv1 ? si.duvdx.zw : si.duvdx.xy, dy = uv1 ? si.duvdy.zw : si.duvdy.xy;
    return vec4(dot(r0.xy, dx), dot(r1.xy, dx), dot(r0.xy, dy), dot(r1.xy, dy));
}

vec4 sampleSlot(Material material, SurfaceInput si, uint slot) {
#ifdef PRISM_EXPLICIT_GRADIENTS
    const vec4 g = slotUvGradients(material, si, slot);
    return textureGrad(materialTextures[slot], slotUv(material, si, slot), g.xy, g.zw);
#else
    return texture(materialTextures[slot], slotUv(material, si, slot));
#endif
}

vec3 envDirection(vec3 d) { return rotateY(d, frame.env.y, frame.env.z); }

// Specular LOD of a roughness under the manifest's per-mip roughness table (piecewise linear).
float specularLod(float roughness) {
    if (!feature(kFeatureMipRoughnessTable)) return roughness * (frame.env.w - 1.0);  // the table is linear
    const uint mips = uint(frame.env.w);
    float prev = 0.0;
    for (uint m = 1u; m < mips; ++m) {
        const float r = frame.mipRoughness[m / 4u][m % 4u];
        if (roughness <= r) return float(m - 1u) + (roughness - prev) / max(r - prev, 1e-6);
        prev = r;
    }
    return float(mips - 1u);
}

vec3 shIrradiance(vec3 n) {
    // Real SH basis, order Y00, Y1-1, Y10, Y11, Y2-2, Y2-1, Y20, Y21, Y22 (coefficients include the cosine lobe
    // and 1/pi: the sum is E(n)/pi).
    const float x = n.x, y = n.y, z = n.z;
    return frame.sh9[0].rgb * 0.282095 + frame.sh9[1].rgb * (0.488603 * y) + frame.sh9[2].rgb * (0.488603 * z) +
           frame.sh9[3].rgb * (0.488603 * x) + frame.sh9[4].rgb * (1.092548 * x * y) +
           frame.sh9[5].rgb * (1.092548 * y * z) + frame.sh9[6].rgb * (0.315392 * (3.0 * z * z - 1.0)) +
           frame.sh9[7].rgb * (1.092548 * x * z) + frame.sh9[8].rgb * (0.546274 * (x * x - y * y));
}

// 0 (shadowed) .. 1 (lit): percentage-closer filtering with hardware bilinear compare taps.
float shadowFactor(uint layer, vec3 worldPos, vec3 n, vec3 l) {
    const Shadow sh = frame.shadows[layer];
    // Normal offset (Holbein; the seed notes' slope-scaled bias is applied by the shadow pass's depth bias):
    // move the lookup point off the surface by about a texel, more where the light grazes the surface.
    const float nl = clamp(dot(n, l), 0.0, 1.0);
    const vec3 p = worldPos + n * (sh.params.y * (1.5 - nl));
    vec4 clip = sh.viewProj * vec4(p, 1.0);
    clip.xyz /= clip.w;
    const vec2 uv = clip.xy * 0.5 + 0.5;
    if (any(lessThan(uv, vec2(0.0))) || any(greaterThan(uv, vec2(sh.params.w))) || clip.z <= 0.0 || clip.z > 1.0)
        return 1.0;
    // Four bilinear compare taps at (+-o, +-o) texels: a smooth (2o+2)^2-texel footprint for the cost of four.
    const float o = sh.params.z * sh.params.x;
    float sum = texture(shadowMaps, vec4(uv + vec2(-o, -o), float(layer), clip.z));
    sum += texture(shadowMaps, vec4(uv + vec2(o, -o), float(layer), clip.z));
    sum += texture(shadowMaps, vec4(uv + vec2(-o, o), float(layer), clip.z));
    sum += texture(shadowMaps, vec4(uv + vec2(o, o), float(layer), clip.z));
    return sum * 0.25;
}

// The shaded, premultiplied radiance of one surface point before exposure (see shadeSurface).
vec4 shadeSurfaceUnexposed(Material material, SurfaceInput si, out bool discarded) {
    discarded = false;
    // --- material inputs ---
    vec4 baseColor = material.baseColorFactor;
    if (feature(kFeatureVertexColor)) baseColor *= si.color;
    vec4 baseTexel = vec4(1.0), mrTexel = vec4(1.0);
    if (hasTexture(material, kMaterialTextureBaseColor)) baseTexel = sampleSlot(material, si, kMaterialTextureBaseColor);
    baseColor *= baseTexel;
    if (hasTexture(material, kMaterialTextureMetallicRoughness))
        mrTexel = sampleSlot(material, si, kMaterialTextureMetallicRoughness);
    const uint alphaMode = material.flags.x;
    if (feature(kFeatureAlphaMask) && alphaMode == kAlphaMask) {
        if (baseColor.a < material.params2.x) discarded = true;
        baseColor.a = 1.0;
    } else if (alphaMode == kAlphaOpaque) {
        baseColor.a = 1.0;
    }

    // --- geometry: the shading frame, facing the viewer for double-sided materials ---
    const vec3 toCamera = frame.cameraPos.w > 0.5 ? frame.cameraPos.xyz - si.worldPos : -frame.cameraDir.xyz;
    const vec3 v = normalize(toCamera);
    vec3 ng = normalize(si.normal);
    if (!si.frontFacing) ng = -ng;  // back faces are only drawn for double-sided materials
    vec3 n = ng;
#ifdef PRISM_DEBUG_VIEWS
    vec3 tangentNormal = vec3(0.5, 0.5, 1.0);
#endif
    if (hasTexture(material, kMaterialTextureNormal) || normalInAlpha(material)) {
        // Where the map is in the alpha channels, the metallic-roughness slot's transform is the normal's too.
        const uint normalSlot = normalInAlpha(material) ? kMaterialTextureMetallicRoughness : kMaterialTextureNormal;
        vec3 t, b;
        // Both frames compiled in: the draw's tangents decide; one: the only kind of draw in the pipeline.
        const bool tangentFrame =
            !feature(kFeatureDerivedFrame) || (feature(kFeatureTangentFrame) && si.hasTangents);
        if (tangentFrame) {
            t = si.tangent.xyz - ng * dot(ng, si.tangent.xyz);
            t = length(t) > 1e-8 ? normalize(t) : vec3(1.0, 0.0, 0.0);
            b = cross(si.frontFacing ? ng : -ng, t) * (si.tangent.w < 0.0 ? -1.0 : 1.0);  // the front's
        } else {
            // No tangents: the frame from screen-space derivatives of position and uv (Schueler 2006).
            const vec4 duv = slotUvGradients(material, si, normalSlot);
            const vec3 dp1 = si.dpdx, dp2 = si.dpdy;
            const vec2 duv1 = duv.xy, duv2 = duv.zw;
            const vec3 dp2perp = cross(dp2, ng), dp1perp = cross(ng, dp1);
            const vec3 tt = dp2perp * duv1.x + dp1perp * duv2.x;
            const vec3 bb = dp2perp * duv1.y + dp1perp * duv2.y;
            // The formula gives dP/du and dP/dv when (dFdx, dFdy) turn counter-clockwise about the normal, as in
            // GL's y-up window; Vulkan's framebuffer y grows down, which negates both. The normal map's +Y is up
            // the image, and glTF's v grows down it: the bitangent is -dP/dv.
            const float orient = dot(cross(dp1, dp2), ng) < 0.0 ? -1.0 : 1.0;
            const float scale = orient * inversesqrt(max(max(dot(tt, tt), dot(bb, bb)), 1e-20));
            t = tt * scale;
            b = -bb * scale;
        }
        // A back face's frame is the front's reversed, t and b with the normal, so that its shading normal is
        // the front's reversed, as glTF asks ("back-faces must have their normals reversed") and as the same
        // bump built as geometry gives; keeping t had mirrored the normal in the surface plane instead.
        if (!si.frontFacing) {
            t = -t;
            b = -b;
        }
        vec3 tn = vec3(0.0, 0.0, 1.0);
        if (hasTexture(material, kMaterialTextureNormal)) tn = sampleSlot(material, si, kMaterialTextureNormal).xyz * 2.0 - 1.0;
        if (normalInAlpha(material)) {
            // The texture held a unit vector: z >= 0 from x and y, as for a two-channel (BC5) map.
            tn.xy = vec2(mrTexel.a, baseTexel.a) * 2.0 - 1.0;
            tn.z = sqrt(max(1.0 - dot(tn.xy, tn.xy), 0.0));
        }
#ifdef PRISM_DEBUG_VIEWS
        tangentNormal = tn * 0.5 + 0.5;
#endif
        tn.xy *= material.params.z;
        const vec3 mapped = mat3(t, b, ng) * tn;
        if (dot(mapped, mapped) > 1e-12) n = normalize(mapped);
    }

    float metallic = material.params.x, roughness = material.params.y;
    float ao = 1.0;
    if (hasTexture(material, kMaterialTextureMetallicRoughness)) {
        roughness *= mrTexel.g;
        metallic *= mrTexel.b;
        if ((material.flags.y & kMaterialOcclusionInMr) != 0u) ao = 1.0 + material.params.w * (mrTexel.r - 1.0);
    }
    metallic = clamp(metallic, 0.0, 1.0);
    roughness = clamp(roughness, 0.0, 1.0);
    if (hasTexture(material, kMaterialTextureOcclusion))
        ao = 1.0 + material.params.w * (sampleSlot(material, si, kMaterialTextureOcclusion).r - 1.0);
    vec3 emissive = material.emissive.rgb;
    if (hasTexture(material, kMaterialTextureEmissive)) emissive *= sampleSlot(material, si, kMaterialTextureEmissive).rgb;

#ifdef PRISM_DEBUG_VIEWS
    const uint debugView = frame.counts.y;
    if (debugView == kDebugShadow) {
        float visibility = 1.0;
        for (uint i = 0u; i < frame.counts.x; ++i) {
            const Light light = frame.lights[i];
            const vec3 l = uint(light.direction.w) == kLightDirectional ? -light.direction.xyz
                                                                         : normalize(light.position.xyz - si.worldPos);
            if (light.color.w >= 0.0) visibility *= dot(ng, l) > 0.0 ? shadowFactor(uint(light.color.w), si.worldPos, ng, l) : 0.0;
        }
        return vec4(vec3(visibility) * baseColor.a, baseColor.a);
    }
    if (debugView != kDebugNone && debugView != kDebugIblOnly && debugView != kDebugDirectOnly) {
        vec3 c = vec3(0.0);
        if (debugView == kDebugBaseColor) c = baseColor.rgb;
        else if (debugView == kDebugNormal) c = n * 0.5 + 0.5;
        else if (debugView == kDebugRoughness) c = vec3(roughness);
        else if (debugView == kDebugMetallic) c = vec3(metallic);
        else if (debugView == kDebugOcclusion) c = vec3(ao);
        else if (debugView == kDebugEmissive) c = emissive;
        else if (debugView == kDebugDepth) c = vec3(-(frame.view * vec4(si.coveredPos, 1.0)).z);
        else if (debugView == kDebugWorldNormal) c = n;
        else if (debugView == kDebugTangentNormal) c = tangentNormal;
        return vec4(c * baseColor.a, baseColor.a);
    }
#endif
    if (feature(kFeatureUnlit) && (material.flags.y & kMaterialUnlit) != 0u) {
        return vec4(baseColor.rgb * baseColor.a, baseColor.a);
    }

    // --- the surface: metallic workflow with KHR_materials_ior and KHR_materials_specular ---
    float specularWeight = material.specularColor.a;
    vec3 specularColor = material.specularColor.rgb;
    if (hasTexture(material, kMaterialTextureSpecular)) specularWeight *= sampleSlot(material, si, kMaterialTextureSpecular).a;
    if (hasTexture(material, kMaterialTextureSpecularColor)) specularColor *= sampleSlot(material, si, kMaterialTextureSpecularColor).rgb;
    const float ior = material.params2.y;
    const float r0 = (ior - 1.0) / (ior + 1.0);
    const vec3 dielectricF0 = min(vec3(r0 * r0) * specularColor, vec3(1.0));
    Surface s;
    s.n = n;
    s.v = v;
    s.cDiff = mix(baseColor.rgb, vec3(0.0), metallic);
    s.f0 = mix(dielectricF0, baseColor.rgb, metallic);
    s.f90 = vec3(1.0);
    // The specular factor scales the dielectric lobe only (a metal's is 1).
    s.specularWeight = mix(specularWeight, 1.0, metallic);
    s.dielectricF0 = dielectricF0;
    s.dielectricWeight = specularWeight;
    s.colouredSpecular = feature(kFeatureSpecularColor);
    s.roughness = roughness;
    s.alpha = roughness * roughness;

    const float nv = clamp(abs(dot(n, v)), 1e-4, 1.0);
    const vec2 ab = textureLod(brdfLut, vec2(nv, roughness), 0.0).rg;
    const float ess = max(ab.x + ab.y, 1e-4);
    const vec3 msScale = 1.0 + s.f0 * (1.0 / ess - 1.0);

    vec3 color = vec3(0.0);
    // --- punctual lights ---
#ifdef PRISM_DEBUG_VIEWS
    const uint lightCount = debugView == kDebugIblOnly ? 0u : frameLightCount();
    const bool ibl = (frame.counts.z & kFrameIbl) != 0u && debugView != kDebugDirectOnly;
    const bool emission = debugView == kDebugNone;
#else
    const uint lightCount = frameLightCount();
    const bool ibl = (frame.counts.z & kFrameIbl) != 0u;
    const bool emission = true;
#endif
    for (uint i = 0u; i < lightCount; ++i) {
        const Light light = frame.lights[i];
        const uint type = uint(light.direction.w);
        vec3 l;
        vec3 e = light.color.rgb;
        if (!feature(kFeatureLocalLights) || type == kLightDirectional) {
            l = -light.direction.xyz;
        } else {
            const vec3 toLight = light.position.xyz - si.worldPos;
            const float d = length(toLight);
            l = toLight / max(d, 1e-8);
            e *= rangeAttenuation(d, light.position.w);
            if (type == kLightSpot) {
                const float cd = dot(light.direction.xyz, -l);
                const float a = clamp(cd * light.spot.x + light.spot.y, 0.0, 1.0);
                e *= a * a;
            }
        }
        if (feature(kFeatureShadows) && light.color.w >= 0.0 && dot(ng, l) > 0.0)
            e *= shadowFactor(uint(light.color.w), si.worldPos, ng, l);
        color += shadePunctual(s, l, e, msScale);
    }

    // --- image-based lighting: split sum with multiple scattering (Fdez-Aguera 2019) ---
    if (ibl) {
        const vec3 r = reflect(-v, n);
        const vec3 ld = textureLod(specularMap, envDirection(r), specularLod(roughness)).rgb;
        const bool sh = !feature(kFeatureIrradianceCube) ||
                        (feature(kFeatureShIrradiance) && (frame.counts.z & kFrameShIrradiance) != 0u);
        const vec3 irr = sh ? max(shIrradiance(envDirection(n)), vec3(0.0))
                            : textureLod(irradianceMap, envDirection(n), 0.0).rgb;
        // Roughness-dependent Fresnel (Fdez-Aguera) on the single-scattering term.
        const float fw = pow(1.0 - nv, 5.0);
        const vec3 kS = s.f0 + (max(vec3(1.0 - roughness), s.f0) - s.f0) * fw;
        const vec3 fssEss = s.specularWeight * (kS * ab.x + ab.y);
        const float ems = 1.0 - (ab.x + ab.y);
        const vec3 fAvg = s.specularWeight * (s.f0 + (1.0 - s.f0) / 21.0);
        const vec3 fmsEms = ems * fssEss * fAvg / (1.0 - fAvg * ems);
        vec3 kD = s.cDiff * (1.0 - fssEss - fmsEms);
        if (s.colouredSpecular) {  // the dielectric lobe's share: KHR_materials_specular's 1 - max(F)
            const vec3 kSd = s.dielectricF0 + (max(vec3(1.0 - roughness), s.dielectricF0) - s.dielectricF0) * fw;
            kD -= s.cDiff * colouredFresnelLoss(s.dielectricWeight * (kSd * ab.x + ab.y));
        }
        const float specAo = specularOcclusion(nv, ao, roughness);
        color += frame.env.x * ((fssEss * ld) * specAo + (fmsEms + kD) * irr * ao);
    }

    if (emission) color += emissive;
    return vec4(color * baseColor.a, baseColor.a);
}

// The shaded, premultiplied radiance of one surface point times the exposure, in [0, M x alpha] with M the
// largest value of the radiance targets (frame.exposure.y: 65504 for half float; the world-normal debug view's
// signed values in [-M x alpha, M x alpha]), so that a premultiplied
// "over" or MSAA average of such values stays finite; `discarded`: a MASK material's alpha is below its cutoff
// (the forward pass discards the fragment).
vec4 shadeSurface(Material material, SurfaceInput si, out bool discarded) {
    const vec4 c = shadeSurfaceUnexposed(material, si, discarded);
    const vec3 limit = vec3(frame.exposure.y * c.a);
#ifdef PRISM_DEBUG_VIEWS
    // World normals are signed (the EXR layer N.X N.Y N.Z): only radiance has 0 for its floor.
    if (frame.counts.y == kDebugWorldNormal) return vec4(clamp(c.rgb * frame.exposure.x, -limit, limit), c.a);
#endif
    return vec4(clamp(c.rgb * frame.exposure.x, vec3(0.0), limit), c.a);
}

#endif  // PRISM_LIB_SURFACE_GLSL
