// The last pass, one fragment per output pixel: the background behind the resolved geometry (both already times
// the exposure: lib/surface.glsl), then tone mapping and the sRGB encode (done by the R8G8B8A8_SRGB attachment's
// store).
//
// The forward pass clears to transparent black and draws premultiplied radiance, so after the MSAA resolve
// alpha is the geometry's coverage (and the opacity of blended layers). Putting the background behind it is one
// premultiplied "over": c + (1 - a) * background. "over" is associative, so this equals drawing the sky first,
// including anti-aliased silhouettes and blended layers; and the sky is evaluated once per pixel instead of once
// per sample inside the MSAA pass (on lavapipe the difference is ~15 ms at 1280x720 with 4 samples).
#include "shared/frame.h"
#include "shared/tonemap.h"

layout(set = 0, binding = 0, std140) uniform FrameBlock { Frame frame; };
// PRISM_COMPOSITE_SKY: the background alone, for the pixels outside every draw's screen rectangle, where the
// visibility path's resolved image is transparent black (Renderer::record draws it there, and this file's full
// composite inside the rectangles): the same pixels without the image fetch (~2.5 ms over a whole 1280x720
// frame on lavapipe; ~1.5 ms of the DamagedHelmet bench frame, whose draw covers a quarter of it). The image stays declared, so that both variants have one descriptor layout.
#ifdef PRISM_COMPOSITE_MSAA
// The forward pass's multisampled image, averaged here: what its MSAA resolve would store, without the resolve
// pass (on lavapipe a full-screen pass of its own: ~8 ms at 1280x720 with 4 samples, against ~5 ms more here).
layout(set = 0, binding = 1) uniform sampler2DMS hdr;  // premultiplied, scene-linear
layout(constant_id = 2) const int kSamples = 4;        // the image's sample count
#else
layout(set = 0, binding = 1) uniform sampler2D hdr;  // resolved (the visibility path, or no MSAA)
#endif
layout(set = 0, binding = 10) uniform samplerCube specularMap;
layout(push_constant, std430) uniform Push { TonemapPush p; };

// Specialised per frame (renderer.cpp): the tone mapper (a kTone* value) and the background kind (frame.counts.w),
// so that only the chosen curve and background run (lavapipe executes every branch); all ones: from the push
// constant and the frame.
layout(constant_id = 0) const uint kToneMapper = 0xffffffffu;
layout(constant_id = 1) const uint kBackground = 0xffffffffu;

layout(location = 0) in vec3 inSky;  // the view ray in the environment's frame (render/composite.vert)
layout(location = 0) out vec4 outLdr;  // display-linear; the SRGB attachment encodes it
#ifdef PRISM_COMPOSITE_HDR
layout(location = 1) out vec4 outHdr;  // scene-linear x exposure, premultiplied (EXR)
#endif

uint toneMapper() { return kToneMapper == 0xffffffffu ? p.mapper : kToneMapper; }

uint backgroundKind() {  // scene::BackgroundKind: 0 skybox, 1 blur, 2 colour, 3 transparent
    return kBackground == 0xffffffffu ? frame.counts.w : kBackground;
}

// Times the exposure, as the resolved image already is (lib/surface.glsl).
vec3 background() {
    const uint kind = backgroundKind();
    if (kind == 2u) return frame.background.rgb * frame.exposure.x;
    return textureLod(specularMap, inSky, frame.background.w).rgb * (frame.env.x * frame.exposure.x);
}

// The pixel's premultiplied radiance and coverage.
vec4 resolvedColor(ivec2 px) {
#if defined(PRISM_COMPOSITE_SKY)
    return vec4(0.0);
#elif defined(PRISM_COMPOSITE_MSAA)
    vec4 sum = vec4(0.0);
    for (int s = 0; s < kSamples; ++s) sum += texelFetch(hdr, px, s);
    return sum * (1.0 / float(kSamples));
#else
    return texelFetch(hdr, px, 0);
#endif
}

// The depth debug view (mapper kCompositeDepthView): the resolved image holds the premultiplied view depth. The
// HDR output keeps it raw (as the EXR layer Z, no background); the display gets the visible depth range
// (Frame.depthRange) mapped white at the nearest to black at the farthest, and behind every surface: by inverse
// depth (disparity, as reversed-Z stores it) through a perspective camera, so that a near model keeps its detail
// in front of a far ground plane; linearly through an orthographic one.
void depthView(vec4 color) {
#ifdef PRISM_COMPOSITE_HDR
    outHdr = color;
#endif
    const float a = clamp(color.a, 0.0, 1.0);
    const float depth = a > 0.0 ? color.r / color.a : 0.0;  // the mean over the pixel's covered samples
    const float z0 = frame.depthRange.x, z1 = frame.depthRange.y;
    const float t = frame.cameraPos.w > 0.0 ? (1.0 / max(depth, 1e-30) - 1.0 / z1) / (1.0 / z0 - 1.0 / z1)
                                            : (z1 - depth) / (z1 - z0);
    // The grey level is the stored value: decoded here from sRGB, which the attachment's store encodes again.
    const float g = a > 0.0 ? clamp(t, 0.0, 1.0) : 0.0;
    const float v = g <= 0.04045 ? g / 12.92 : pow((g + 0.055) / 1.055, 2.4);
    outLdr = backgroundKind() == 3u ? vec4(vec3(v), a) : vec4(vec3(v * a), 1.0);  // over black otherwise
}

void main() {
    vec4 color = resolvedColor(ivec2(gl_FragCoord.xy));
    if (toneMapper() == kCompositeDepthView) {  // specialised away in every other frame
        depthView(color);
        return;
    }
    if (backgroundKind() != 3u) color = vec4(color.rgb + (1.0 - color.a) * background(), 1.0);
    const float a = clamp(color.a, 0.0, 1.0);
#ifdef PRISM_COMPOSITE_HDR
    outHdr = vec4(min(color.rgb, vec3(frame.exposure.y)), color.a);  // the attachment format's largest value
#endif
    // Un-premultiply before the (non-linear) tone curve: PNG stores straight alpha.
    const vec3 straight = a > 0.0 ? color.rgb / a : vec3(0.0);
    outLdr = vec4(toneMap(straight, toneMapper()), a);
}
