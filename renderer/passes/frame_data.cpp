#include "passes/frame_data.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <optional>

#include <glm/gtc/matrix_transform.hpp>

#include "config.h"
#include "scene/camera.h"

namespace prism::passes {
namespace {

constexpr float kPi = 3.14159265358979323846f;

// An orthonormal camera-to-world matrix at `eye` looking along unit `dir` (any roll).
glm::mat4 frameAlong(const glm::vec3& eye, const glm::vec3& dir) { return scene::lookAtCamera(eye, eye + dir).world; }

// The corners of the part of the view frustum that can hold scene geometry: from the near plane to the farthest
// corner of the bounds (an infinite far plane is cut there).
std::array<glm::vec3, 8> visibleFrustum(const scene::Camera& cam, const glm::mat4& camWorld, float aspect,
                                        const scene::Bounds& bounds) {
    const glm::vec3 eye(camWorld[3]);
    float far = 0;
    for (int i = 0; i < 8; ++i) {
        const glm::vec3 p((i & 1) ? bounds.max.x : bounds.min.x, (i & 2) ? bounds.max.y : bounds.min.y,
                          (i & 4) ? bounds.max.z : bounds.min.z);
        far = std::max(far, glm::length(p - eye));
    }
    if (cam.zfar > cam.znear) far = std::min(far, cam.zfar);
    const float near = std::min(cam.znear, far);
    std::array<glm::vec3, 8> out{};
    for (int i = 0; i < 8; ++i) {
        const float t = (i & 4) ? far : near;
        float h = cam.ymag;
        if (cam.projection == scene::Projection::Perspective) h = t * std::tan(cam.yfov * 0.5f);
        const float w = h * aspect;
        const glm::vec3 local((i & 1) ? w : -w, (i & 2) ? h : -h, -t);
        out[i] = glm::vec3(camWorld * glm::vec4(local, 1.0f));
    }
    return out;
}

// The box faces of 8 corners indexed by bits (x, y, z), as corner lists in order round each face: visibleFrustum's
// corners and a transformed bounding box's alike.
constexpr int kBoxFaces[6][4] = {{0, 1, 3, 2}, {4, 5, 7, 6}, {0, 2, 6, 4}, {1, 3, 7, 5}, {0, 1, 5, 4}, {2, 3, 7, 6}};

// The nearest and farthest view depth of the primitives' (transformed) bounding boxes inside the view frustum
// `frustum` (visibleFrustum's corners): the depth debug view's display range. The extremes of a convex body lie
// at its vertices, and those of a box clipped by the frustum are its faces clipped by the frustum's planes
// (corners, edges through planes, frustum edges through faces) plus the frustum's corners inside the box.
// Boxes, not triangles: conservative for a curved mesh, exact for a flat one (a ground plane's box is the plane,
// whose nearest visible point is where the view's lower edge meets it). Nothing when no box is in view.
std::optional<glm::vec2> visibleDepthRange(const scene::Model& model, const glm::vec3& eye, const glm::vec3& forward,
                            const std::array<glm::vec3, 8>& frustum) {
    glm::vec3 centre(0);
    for (const glm::vec3& c : frustum) centre += c * 0.125f;
    std::vector<glm::vec4> planes;  // inward: dot(xyz, p) + w >= 0 inside
    for (const auto& f : kBoxFaces) {
        glm::vec3 n = glm::cross(frustum[f[1]] - frustum[f[0]], frustum[f[3]] - frustum[f[0]]);
        if (glm::length(n) < 1e-20f) continue;  // a frustum of no depth: its other planes bound it
        n = glm::normalize(n);
        if (glm::dot(n, centre - frustum[f[0]]) < 0) n = -n;
        planes.emplace_back(n, -glm::dot(n, frustum[f[0]]));
    }
    float lo = std::numeric_limits<float>::max(), hi = -lo;
    auto take = [&](const glm::vec3& p) {
        const float d = glm::dot(p - eye, forward);
        lo = std::min(lo, d);
        hi = std::max(hi, d);
    };
    std::vector<glm::vec3> poly, next;
    for (const scene::Instance& inst : model.instances)
        for (const scene::Primitive& prim : model.meshes[inst.mesh].primitives) {
            if (prim.bounds.empty()) continue;
            std::array<glm::vec3, 8> box;
            for (int i = 0; i < 8; ++i)
                box[i] = glm::vec3(inst.world * glm::vec4((i & 1) ? prim.bounds.max.x : prim.bounds.min.x,
                                                          (i & 2) ? prim.bounds.max.y : prim.bounds.min.y,
                                                          (i & 4) ? prim.bounds.max.z : prim.bounds.min.z, 1.0f));
            for (const auto& f : kBoxFaces) {  // Sutherland-Hodgman, plane by plane
                poly.assign({box[f[0]], box[f[1]], box[f[2]], box[f[3]]});
                for (const glm::vec4& pl : planes) {
                    next.clear();
                    for (size_t i = 0; i < poly.size(); ++i) {
                        const glm::vec3 &a = poly[i], &b = poly[(i + 1) % poly.size()];
                        const float da = glm::dot(glm::vec3(pl), a) + pl.w, db = glm::dot(glm::vec3(pl), b) + pl.w;
                        if (da >= 0) next.push_back(a);
                        if ((da >= 0) != (db >= 0)) next.push_back(a + (b - a) * (da / (da - db)));
                    }
                    poly.swap(next);
                    if (poly.empty()) break;
                }
                for (const glm::vec3& p : poly) take(p);
            }
            // The frustum's corners inside the box (a camera inside a room's box): in the box's own frame.
            const glm::mat4 toLocal = glm::inverse(inst.world);
            const glm::vec3 pad = (prim.bounds.max - prim.bounds.min) * 1e-4f;
            for (const glm::vec3& c : frustum) {
                const glm::vec3 q(toLocal * glm::vec4(c, 1.0f));
                if (glm::all(glm::greaterThanEqual(q, prim.bounds.min - pad)) &&
                    glm::all(glm::lessThanEqual(q, prim.bounds.max + pad)))
                    take(c);
            }
        }
    if (lo > hi) return std::nullopt;
    return glm::vec2(lo, hi);
}

// Directional light: an orthographic camera whose box holds every caster (the whole scene along the light) and,
// across the light, the part of the scene the camera can see (a large ground plane then does not dilute the
// shadow map's resolution).
ShadowCaster directionalShadow(const scene::Bounds& bounds, const std::array<glm::vec3, 8>& visible,
                               const glm::vec3& dir, uint32_t mapSize) {
    const glm::vec3 c = bounds.center();
    const float r = std::max(bounds.radius(), 1e-3f);
    scene::Camera cam;
    cam.projection = scene::Projection::Orthographic;
    cam.world = frameAlong(c - dir * (2.0f * r), dir);
    // Tight box in light space around the 8 corners.
    const glm::mat4 view = scene::viewMatrix(cam);
    glm::vec3 lo(1e30f), hi(-1e30f);
    for (int i = 0; i < 8; ++i) {
        const glm::vec3 p((i & 1) ? bounds.max.x : bounds.min.x, (i & 2) ? bounds.max.y : bounds.min.y,
                          (i & 4) ? bounds.max.z : bounds.min.z);
        const glm::vec3 q(view * glm::vec4(p, 1));
        lo = glm::min(lo, q);
        hi = glm::max(hi, q);
    }
    glm::vec3 vlo(1e30f), vhi(-1e30f);
    for (const glm::vec3& p : visible) {
        const glm::vec3 q(view * glm::vec4(p, 1));
        vlo = glm::min(vlo, q);
        vhi = glm::max(vhi, q);
    }
    const glm::vec2 xlo = glm::max(glm::vec2(lo), glm::vec2(vlo)), xhi = glm::min(glm::vec2(hi), glm::vec2(vhi));
    if (xlo.x < xhi.x && xlo.y < xhi.y) {
        lo = glm::vec3(xlo, lo.z);
        hi = glm::vec3(xhi, hi.z);
    }
    // Centre the camera on the box so the symmetric projection fits it; pad by a few texels for PCF.
    const glm::vec3 mid = (lo + hi) * 0.5f;
    const float half = std::max(hi.x - lo.x, hi.y - lo.y) * 0.5f;
    const float pad = half * 8.0f / float(mapSize);
    cam.world = cam.world * glm::translate(glm::mat4(1), glm::vec3(mid.x, mid.y, 0));
    cam.xmag = cam.ymag = half + pad;
    cam.znear = std::max(-hi.z - r * 0.01f, 1e-3f);
    cam.zfar = -lo.z + r * 0.01f;
    ShadowCaster s;
    s.viewProj = scene::projectionMatrix(cam, 1.0f) * scene::viewMatrix(cam);
    s.texelWorld = 2.0f * cam.ymag / float(mapSize);
    return s;
}

// Spot light: a perspective camera covering the outer cone.
ShadowCaster spotShadow(const scene::Bounds& bounds, const scene::Light& light, uint32_t mapSize) {
    const float r = std::max(bounds.radius(), 1e-3f);
    const float reach = glm::length(light.position - bounds.center()) + r;
    scene::Camera cam;
    cam.projection = scene::Projection::Perspective;
    cam.yfov = std::min(2.0f * light.outerConeAngle + 0.05f, 3.0f);
    cam.znear = std::max(reach * 1e-3f, 1e-3f);
    cam.zfar = light.range > 0 ? std::min(light.range, reach) : reach;
    cam.world = frameAlong(light.position, light.direction);
    ShadowCaster s;
    s.viewProj = scene::projectionMatrix(cam, 1.0f) * scene::viewMatrix(cam);
    // Texel size at the middle of the scene's depth range.
    const float dist = glm::length(light.position - bounds.center());
    s.texelWorld = 2.0f * dist * std::tan(cam.yfov * 0.5f) / float(mapSize);
    return s;
}

}  // namespace

FrameData buildFrame(const scene::Scene& scene, const EnvironmentInfo& env, const FrameOptions& options) {
    FrameData out;
    gpu::Frame& f = out.frame;
    const float aspect =
        options.aspect > 0.0f ? options.aspect : float(options.width) / float(std::max(options.height, 1u));
    const scene::Camera& cam = scene.camera;
    f.view = scene::viewMatrix(cam);
    f.proj = scene::projectionMatrix(cam, cam.aspectRatio > 0 ? cam.aspectRatio : aspect);
    f.viewProj = f.proj * f.view;
    const glm::mat4 camWorld = glm::inverse(f.view);
    const bool perspective = cam.projection == scene::Projection::Perspective;
    f.cameraPos = glm::vec4(glm::vec3(camWorld[3]), perspective ? 1.0f : 0.0f);
    f.cameraDir = glm::vec4(-glm::normalize(glm::vec3(camWorld[2])), 0.0f);
    f.viewport = glm::vec4(float(options.width), float(options.height), 1.0f / float(std::max(options.width, 1u)),
                           1.0f / float(std::max(options.height, 1u)));
    f.exposure = glm::vec4(std::exp2(scene.render.exposure), options.maxRadiance, 0, 0);

    // Environment.
    const scene::Environment& e = scene.environment;
    // Reduced modulo 360 (exactly, in double) first: float radians of a large angle lose the angle.
    const float rot = float(std::fmod(double(e.rotationDegrees), 360.0) * (3.14159265358979323846 / 180.0));
    const auto mips = uint32_t(std::min<size_t>(env.roughness.size(), PRISM_MAX_SPECULAR_MIPS));
    // The intensity times the cubes' radiance scale (x multiplies every cube fetch); the SH9 coefficients, which
    // are not scaled, are divided by it (a power of two: exact).
    f.env = glm::vec4(env.present ? e.intensity * env.radianceScale : 0.0f, std::cos(rot), std::sin(rot),
                      float(std::max(mips, 1u)));
    for (uint32_t m = 0; m < mips; ++m) f.mipRoughness[m / 4][m % 4] = env.roughness[m];
    for (int i = 0; i < 9; ++i) f.sh9[i] = glm::vec4(env.sh9[i][0], env.sh9[i][1], env.sh9[i][2], 0) / env.radianceScale;
    // Blur background: the LOD whose roughness is the requested one (same piecewise-linear map as the shader).
    float blurLod = 0;
    if (e.background == scene::BackgroundKind::Blur && mips > 1) {
        blurLod = float(mips - 1);
        for (uint32_t m = 1; m < mips; ++m)
            if (e.blurRoughness <= env.roughness[m]) {
                const float r0 = env.roughness[m - 1], r1 = env.roughness[m];
                blurLod = float(m - 1) + (e.blurRoughness - r0) / std::max(r1 - r0, 1e-6f);
                break;
            }
    }
    f.background = glm::vec4(e.backgroundColor, blurLod);
    uint32_t flags = 0;
    if (env.present) flags |= gpu::kFrameIbl;
    if (env.useSh) flags |= gpu::kFrameShIrradiance;
    f.counts = glm::uvec4(0, options.debugView, flags, uint32_t(e.background));

    // Lights, and the shadow casters among them.
    const scene::Bounds bounds = scene.model.bounds();
    const std::array<glm::vec3, 8> visible =
        visibleFrustum(cam, camWorld, cam.aspectRatio > 0 ? cam.aspectRatio : aspect, bounds);
    if (options.debugView == gpu::kDebugDepth) {
        const glm::vec2 r = visibleDepthRange(scene.model, glm::vec3(f.cameraPos), glm::vec3(f.cameraDir), visible)
                                .value_or(glm::vec2(0));
        const float z0 = std::max(r.x, std::max(cam.znear, 0.0f));
        f.depthRange = glm::vec4(z0, std::max(r.y, z0 * 1.0001f + 1e-6f), 0, 0);
    }
    uint32_t n = 0;
    std::vector<std::string> unshadowed;  // casters past PRISM_MAX_SHADOWS: one warning names them all
    for (size_t i = 0; i < scene.model.lights.size(); ++i) {
        const scene::Light& l = scene.model.lights[i];
        if (n == PRISM_MAX_LIGHTS) {
            std::string names;
            for (size_t k = i; k < scene.model.lights.size(); ++k)
                names += (names.empty() ? "'" : ", '") + scene.model.lights[k].name + "'";
            out.warnings.push_back(std::to_string(scene.model.lights.size()) + " lights: only the first " +
                                   std::to_string(PRISM_MAX_LIGHTS) + " are rendered; left out: " + names);
            break;
        }
        gpu::Light& g = f.lights[n++];
        g.position = glm::vec4(l.position, l.range);
        g.direction = glm::vec4(glm::normalize(l.direction), float(uint32_t(l.type)));
        g.color = glm::vec4(l.color * l.intensity, -1.0f);
        const float cosOuter = std::cos(l.outerConeAngle), cosInner = std::cos(l.innerConeAngle);
        const float scale = 1.0f / std::max(1e-3f, cosInner - cosOuter);
        g.spot = glm::vec4(scale, -cosOuter * scale, 0, 0);
        if (!l.castShadows || bounds.empty()) continue;
        if (l.type == scene::LightType::Point) {
            out.warnings.push_back("light '" + l.name + "': point-light shadows are not supported; rendered without");
            continue;
        }
        if (out.shadows.size() == PRISM_MAX_SHADOWS) {
            unshadowed.push_back("'" + l.name + "'");
            continue;
        }
        const uint32_t texels = options.shadowTexels > 0 ? std::min(options.shadowTexels, options.shadowMapSize)
                                                         : options.shadowMapSize;
        ShadowCaster s = l.type == scene::LightType::Directional
                             ? directionalShadow(bounds, visible, glm::normalize(l.direction), texels)
                             : spotShadow(bounds, l, texels);
        s.light = uint32_t(i);
        s.texels = texels;
        // Onto the layer's top-left square of that side: clip x and y from [-1, 1] to [-1, 2u - 1], u its
        // share of the layer (the lookup's uv = clip * 0.5 + 0.5 then spans [0, u]).
        const float u = float(texels) / float(options.shadowMapSize);
        if (texels != options.shadowMapSize) {
            glm::mat4 square(1.0f);
            square[0][0] = square[1][1] = u;
            square[3][0] = square[3][1] = u - 1.0f;
            s.viewProj = square * s.viewProj;
        }
        const auto layer = uint32_t(out.shadows.size());
        g.color.w = float(layer);
        f.shadows[layer].viewProj = s.viewProj;
        f.shadows[layer].params = glm::vec4(1.0f / float(options.shadowMapSize), s.texelWorld,
                                            config::kShadowPcfOffset, u);
        out.shadows.push_back(s);
    }
    if (!unshadowed.empty()) {
        std::string names;
        for (const std::string& u : unshadowed) names += (names.empty() ? "" : ", ") + u;
        out.warnings.push_back("more than " + std::to_string(PRISM_MAX_SHADOWS) + " shadow casters: light" +
                               (unshadowed.size() > 1 ? "s " : " ") + names + " rendered without a shadow");
    }
    f.counts.x = n;
    return out;
}

bool anythingInView(const scene::Scene& scene, float aspect) {
    const scene::Camera& cam = scene.camera;
    const glm::mat4 camWorld = glm::inverse(scene::viewMatrix(cam));
    const float a = cam.aspectRatio > 0 ? cam.aspectRatio : aspect;
    const std::array<glm::vec3, 8> frustum = visibleFrustum(cam, camWorld, a, scene.model.bounds());
    return visibleDepthRange(scene.model, glm::vec3(camWorld[3]), -glm::normalize(glm::vec3(camWorld[2])), frustum)
        .has_value();
}

}  // namespace prism::passes
