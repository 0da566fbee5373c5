#include "scene/camera.h"

#include <algorithm>
#include <cmath>

namespace prism::scene {

namespace {

// A unit vector perpendicular to n (n unit).
glm::vec3 anyPerpendicular(glm::vec3 n) {
    const glm::vec3 axis = std::abs(n.x) < 0.9f ? glm::vec3(1, 0, 0) : glm::vec3(0, 1, 0);
    return glm::normalize(glm::cross(n, axis));
}

// Camera-to-world from the backward axis (unit, +Z of the camera), an up hint and the position.
glm::mat4 cameraFrame(glm::vec3 back, glm::vec3 upHint, glm::vec3 position) {
    glm::vec3 up = upHint - glm::dot(upHint, back) * back;
    if (glm::length(up) < 1e-6f) up = anyPerpendicular(back);
    up = glm::normalize(up);
    const glm::vec3 right = glm::cross(up, back);
    glm::mat4 m(1.0f);
    m[0] = glm::vec4(right, 0);
    m[1] = glm::vec4(up, 0);
    m[2] = glm::vec4(back, 0);
    m[3] = glm::vec4(position, 1);
    return m;
}

}  // namespace

glm::mat4 rigidCameraWorld(const glm::mat4& world) {
    glm::vec3 back = robustNormalize(glm::vec3(world[2]));
    if (back == glm::vec3(0)) back = glm::vec3(0, 0, 1);
    // The right axis is derived, not read, so a mirroring parent cannot flip the image either.
    return cameraFrame(back, robustNormalize(glm::vec3(world[1])), glm::vec3(world[3]));
}

glm::mat4 viewMatrix(const Camera& camera) {
    const glm::mat4 frame = rigidCameraWorld(camera.world);
    const glm::mat3 r(frame);
    const glm::mat3 rt = glm::transpose(r);
    glm::mat4 view(rt);
    view[3] = glm::vec4(-(rt * glm::vec3(frame[3])), 1);
    return view;
}

bool sameView(const Camera& a, const Camera& b) {
    if (a.world != b.world || a.projection != b.projection || a.aspectRatio != b.aspectRatio ||
        a.znear != b.znear || a.zfar != b.zfar)
        return false;
    return a.projection == Projection::Orthographic ? a.ymag == b.ymag : a.yfov == b.yfov;
}

glm::mat4 projectionMatrix(const Camera& camera, float imageAspect) {
    const float aspect = camera.aspectRatio > 0 ? camera.aspectRatio : (imageAspect > 0 ? imageAspect : 1.0f);
    const float n = camera.znear;
    glm::mat4 p(0.0f);  // p[column][row]
    if (camera.projection == Projection::Perspective) {
        const float f = 1.0f / std::tan(camera.yfov * 0.5f);
        p[0][0] = f / aspect;
        p[1][1] = -f;  // Vulkan NDC y is down
        p[2][3] = -1;  // w = -z_view
        if (camera.zfar > n) {
            // depth = (A z + B) / -z with depth(-n) = 1, depth(-far) = 0.
            const float far = camera.zfar;
            p[2][2] = n / (far - n);
            p[3][2] = n * far / (far - n);
        } else {
            p[2][2] = 0;  // the limit far -> infinity: depth = n / -z
            p[3][2] = n;
        }
    } else {
        const float ymag = camera.ymag > 0 ? camera.ymag : 1.0f;
        const float far = camera.zfar > n ? camera.zfar : n + kOrthoDefaultDepth;
        p[0][0] = 1.0f / (ymag * aspect);
        p[1][1] = -1.0f / ymag;
        // depth = A z + B with depth(-n) = 1, depth(-far) = 0.
        p[2][2] = 1.0f / (far - n);
        p[3][2] = far / (far - n);
        p[3][3] = 1;
    }
    return p;
}

Camera lookAtCamera(glm::vec3 eye, glm::vec3 target, glm::vec3 up) {
    Camera c;
    c.name = "look-at";
    // robustNormalize: a target 1e30 away, or an up of 1e-30, is still a direction (|v|^2 leaves float's range).
    glm::vec3 forward = robustNormalize(target - eye);
    if (forward == glm::vec3(0)) forward = glm::vec3(0, 0, -1);
    glm::vec3 hint = robustNormalize(up);
    if (hint == glm::vec3(0)) hint = glm::vec3(0, 1, 0);
    const float along = glm::dot(forward, hint);
    if (std::abs(along) > 0.9999f) {
        // Looking along the up vector: continue the roll an orbit has just before the pole (theta 0 = from +Z):
        // down onto the target, up in the image is -Z; up at it, +Z (for up = +Y; other ups use the same rule).
        const glm::vec3 z = std::abs(hint.z) < 0.9f ? glm::vec3(0, 0, 1) : glm::vec3(0, 1, 0);
        hint = along > 0 ? z : -z;
    }
    c.world = cameraFrame(-forward, hint, eye);
    c.lookAt = std::array<glm::vec3, 3>{eye, target, up};
    return c;
}

glm::vec3 orbitEye(glm::vec3 target, float thetaDeg, float phiDeg, float radius) {
    const float theta = glm::radians(thetaDeg), phi = glm::radians(phiDeg);
    return target + radius * glm::vec3(std::sin(phi) * std::sin(theta), std::cos(phi), std::sin(phi) * std::cos(theta));
}

Camera orbitCamera(glm::vec3 target, float thetaDeg, float phiDeg, float radius, glm::vec3 up) {
    Camera c = lookAtCamera(orbitEye(target, thetaDeg, phiDeg, radius), target, up);
    c.name = "orbit";
    return c;
}

float frameDistance(float radius, float yfov, float aspect) {
    const float halfV = yfov * 0.5f;
    const float halfH = std::atan(std::tan(halfV) * (aspect > 0 ? aspect : 1.0f));
    const float half = std::min(halfV, halfH);
    return kFrameMargin * radius / std::sin(half);
}

float defaultNear(float distance, float radius) {
    const float gap = std::max(distance - radius, 0.0f);
    return std::max({gap * 0.25f, std::max(distance, radius) * 1e-6f, kMinCameraNear});
}

Camera frameBounds(const Bounds& bounds, float aspect, float yfov, float thetaDeg, float phiDeg) {
    const glm::vec3 centre = bounds.empty() ? glm::vec3(0) : bounds.center();
    const float radius = bounds.empty() || bounds.radius() <= 0 ? 1.0f : bounds.radius();
    const float distance = frameDistance(radius, yfov, aspect);
    Camera c = orbitCamera(centre, thetaDeg, phiDeg, distance);
    c.name = "framed";
    c.projection = Projection::Perspective;
    c.yfov = yfov;
    c.znear = defaultNear(distance, radius);
    c.zfar = 0;
    return c;
}

PixelPoint projectToPixel(const Camera& camera, glm::vec3 world, uint32_t width, uint32_t height) {
    const float aspect = height ? float(width) / float(height) : 1.0f;
    const glm::vec4 view = viewMatrix(camera) * glm::vec4(world, 1);
    const glm::vec4 clip = projectionMatrix(camera, aspect) * view;
    PixelPoint out;
    out.inFront = view.z < 0;
    if (clip.w == 0) return out;
    const glm::vec3 ndc = glm::vec3(clip) / clip.w;
    // Vulkan viewport (0, 0, width, height): NDC -1 is the left / top edge.
    out.pixel = {(ndc.x * 0.5f + 0.5f) * float(width), (ndc.y * 0.5f + 0.5f) * float(height)};
    out.depth = ndc.z;
    return out;
}

}  // namespace prism::scene
