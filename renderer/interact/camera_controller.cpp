#include "interact/camera_controller.h"

#include <algorithm>
#include <cmath>

#include <glm/gtc/matrix_transform.hpp>

#include "scene/camera.h"

namespace prism::interact {

namespace {

constexpr glm::vec3 kWorldUp{0, 1, 0};
constexpr float kHalfPi = 1.57079632679f;
// Distances beyond these multiples of the scene radius lose the scene to float precision (too close) or
// shrink it to nothing (too far); dolly stops there.
constexpr float kMinDistanceOfRadius = 1e-5f, kMaxDistanceOfRadius = 1e5f;
// An orthographic camera keeps the scene's centre at least this many radii ahead: outside the sphere, with air.
constexpr float kOrthoClearance = 1.1f;

glm::vec3 anyPerpendicular(glm::vec3 n) {
    const glm::vec3 axis = std::abs(n.x) < 0.9f ? glm::vec3(1, 0, 0) : glm::vec3(0, 1, 0);
    return glm::normalize(glm::cross(n, axis));
}

// The rotation of camera.world without scale or shear, built as scene::viewMatrix builds it (back axis kept,
// up made perpendicular, right derived), so that the controller starts from exactly the view rendered.
glm::quat rotationOf(const glm::mat4& world) {
    glm::vec3 back(world[2]);
    back = glm::length(back) < 1e-12f ? glm::vec3(0, 0, 1) : glm::normalize(back);
    glm::vec3 up = glm::vec3(world[1]) - glm::dot(glm::vec3(world[1]), back) * back;
    up = glm::length(up) < 1e-6f ? anyPerpendicular(back) : glm::normalize(up);
    return glm::normalize(glm::quat_cast(glm::mat3(glm::cross(up, back), up, back)));
}

// Bell's virtual trackball: the point of the surface under `pixel`, as a unit direction in view space (x right,
// y up, z towards the viewer). A sphere of radius 1 near the centre, the hyperbola z = 1 / (2 d) beyond
// d = 1 / sqrt(2), where the two meet with the same slope: drags off the ball still turn smoothly.
glm::vec3 trackballPoint(glm::vec2 pixel, glm::vec2 viewport) {
    const float radius = 0.5f * std::min(viewport.x, viewport.y);
    const glm::vec2 p((pixel.x - 0.5f * viewport.x) / radius, (0.5f * viewport.y - pixel.y) / radius);
    const float d2 = glm::dot(p, p);
    const float z = d2 <= 0.5f ? std::sqrt(1.0f - d2) : 0.5f / std::sqrt(d2);
    return glm::normalize(glm::vec3(p, z));
}

bool usable(glm::vec2 viewport) { return viewport.x > 0 && viewport.y > 0; }

}  // namespace

CameraController CameraController::fromCamera(const scene::Camera& camera, const scene::Bounds& sceneBounds) {
    CameraController c;
    c.setFromCamera(camera, sceneBounds);
    return c;
}

void CameraController::setFromCamera(const scene::Camera& camera, const scene::Bounds& sceneBounds) {
    sceneCentre_ = sceneBounds.empty() ? glm::vec3(0) : sceneBounds.center();
    sceneRadius_ = sceneBounds.empty() || sceneBounds.radius() <= 0 ? 1.0f : sceneBounds.radius();
    name_ = camera.name;
    projection_ = camera.projection;
    orientation_ = rotationOf(camera.world);

    const glm::vec3 eye(camera.world[3]);
    const glm::vec3 f = forward();
    // A pivot closer than this is no pivot: orbiting would only spin the camera on the spot.
    const float tooClose = sceneRadius_ * 1e-3f;
    const float ahead = glm::dot(sceneCentre_ - eye, f);
    const float away = glm::length(sceneCentre_ - eye);
    distance_ = ahead > tooClose ? ahead : away > tooClose ? away : sceneRadius_;
    target_ = eye + f * distance_;

    if (projection_ == scene::Projection::Orthographic) {
        const float ymag = camera.ymag > 0 ? camera.ymag : 1.0f;  // projectionMatrix's fallback
        fovY_ = std::clamp(2.0f * std::atan(ymag / distance_), 1e-4f, 3.0f);
    } else {
        fovY_ = camera.yfov > 0 && camera.yfov < 3.14f ? camera.yfov : glm::radians(scene::kDefaultFovYDeg);
    }
    initial_ = state();
    source_ = camera;
}

scene::Camera CameraController::camera() const {
    // Not moved since setFromCamera: that camera itself, so that the window shows what a headless render of
    // the same scene gives, bit for bit.
    if (source_ && state() == initial_) return *source_;
    scene::Camera c;
    c.name = name_;
    c.projection = projection_;
    c.yfov = fovY_;
    // A moved view is the user's, in the window's aspect: a glTF camera's own aspect ratio stays with the
    // camera (a save, whose scene files have no aspect ratio, could not give it back).
    c.aspectRatio = 0;
    const glm::vec3 f = forward();
    glm::vec3 eye = this->eye();
    if (projection_ == scene::Projection::Orthographic) {
        const float ahead = glm::dot(sceneCentre_ - eye, f);
        if (ahead < sceneRadius_ * kOrthoClearance) eye -= f * (sceneRadius_ * kOrthoClearance - ahead);
        c.ymag = distance_ * std::tan(fovY_ * 0.5f);
        c.xmag = c.ymag;  // unused: projectionMatrix takes the half width from the image's aspect
        c.znear = scene::defaultNear(glm::length(sceneCentre_ - eye), sceneRadius_);
        // Past the far side of the sphere and past the target, whichever is further.
        const float deepest = std::max(glm::dot(sceneCentre_ - eye, f) + sceneRadius_, glm::dot(target_ - eye, f));
        c.zfar = c.znear + deepest * 1.5f;
    } else {
        c.znear = scene::defaultNear(glm::length(sceneCentre_ - eye), sceneRadius_);
        c.zfar = 0;
    }
    // Through lookAtCamera, as a saved scene file's lookAt is loaded (scene::Camera::lookAt keeps the numbers):
    // the headless render of a saved view is this one's, bit for bit. Without roll (turntable, fly) the up is
    // world +Y exactly, which the loader reads back unchanged; with roll, the camera's own up.
    const glm::vec3 u = up();
    const bool level = std::abs(glm::dot(glm::cross(f, u), kWorldUp)) < 1e-6f;
    const float reach = std::max(1.0f, glm::length(eye));
    const glm::vec3 target = glm::length(target_ - eye) > 1e-3f * reach ? target_ : eye + f * reach;
    const scene::Camera placed = scene::lookAtCamera(eye, target, level ? kWorldUp : u);
    c.world = placed.world;
    c.lookAt = placed.lookAt;
    return c;
}

glm::vec3 CameraController::eye() const { return target_ - forward() * distance_; }
glm::vec3 CameraController::forward() const { return orientation_ * glm::vec3(0, 0, -1); }
glm::vec3 CameraController::right() const { return orientation_ * glm::vec3(1, 0, 0); }
glm::vec3 CameraController::up() const { return orientation_ * glm::vec3(0, 1, 0); }

void CameraController::turn(float yaw, float pitch, bool aboutEye) {
    const glm::vec3 eye = this->eye();
    const glm::vec3 f = forward();
    // Elevation of the view direction; the pitch may not take it past the limit, but a camera that starts
    // beyond it (a look-at straight down) is not snapped back either, only kept from going further.
    const float limit = kHalfPi - tuning_.poleMarginRadians;
    const float e0 = std::asin(std::clamp(f.y, -1.0f, 1.0f));
    const float e1 = pitch > 0 ? std::min(e0 + pitch, std::max(e0, limit)) : std::max(e0 + pitch, std::min(e0, -limit));
    // The horizontal axis perpendicular to the view: rotating about it changes the elevation by exactly the
    // angle, with or without roll. Looking straight along Y it is undefined; local X is horizontal there.
    glm::vec3 axis = glm::cross(f, kWorldUp);
    axis = glm::length(axis) < 1e-6f ? right() : glm::normalize(axis);
    orientation_ = glm::angleAxis(yaw, kWorldUp) * glm::angleAxis(e1 - e0, axis) * orientation_;
    renormalise();
    if (aboutEye) target_ = eye + forward() * distance_;
}

void CameraController::orbit(float dxPixels, float dyPixels, glm::vec2 viewport) {
    if (!usable(viewport)) return;
    const float k = tuning_.orbitRadiansPerHeight / viewport.y;
    // Negative angles: a drag to the right turns the camera left about the target, so the scene follows the
    // cursor; a drag down lifts the camera (dy grows downwards).
    turn(-dxPixels * k, -dyPixels * k, false);
}

void CameraController::arcball(glm::vec2 fromPixel, glm::vec2 toPixel, glm::vec2 viewport) {
    if (!usable(viewport) || fromPixel == toPixel) return;
    const glm::vec3 v0 = trackballPoint(fromPixel, viewport), v1 = trackballPoint(toPixel, viewport);
    // The shortest rotation from v0 to v1 (half-angle form: (1 + cos, sin * axis), normalised). Shoemake's
    // arcball uses twice that angle; the single angle keeps the ball point under the cursor. Both points
    // have z > 0, so they are never opposite.
    const glm::quat q = glm::normalize(glm::quat(1.0f + glm::dot(v0, v1), glm::cross(v0, v1)));
    // q turns the scene in view space; the camera turns the other way about the target.
    orientation_ = orientation_ * glm::conjugate(q);
    renormalise();
}

glm::vec2 CameraController::halfExtents(glm::vec2 viewport) const {
    const float halfH = distance_ * std::tan(fovY_ * 0.5f);
    // The camera's own aspect ratio while it is shown unmoved (camera()), else the viewport's.
    const float own = source_ && state() == initial_ ? source_->aspectRatio : 0.0f;
    const float aspect = own > 0 ? own : viewport.x / viewport.y;
    return {halfH * aspect, halfH};
}

glm::vec2 CameraController::planeOffset(glm::vec2 pixel, glm::vec2 viewport) const {
    const glm::vec2 ndc = pixel / viewport * 2.0f - 1.0f;  // y down, as the pixels
    const glm::vec2 half = halfExtents(viewport);
    return {ndc.x * half.x, -ndc.y * half.y};
}

void CameraController::pan(float dxPixels, float dyPixels, glm::vec2 viewport) {
    if (!usable(viewport)) return;
    const State before = state();
    const glm::vec2 perPixel = 2.0f * halfExtents(viewport) / viewport;
    // The camera moves against the drag so the scene moves with it.
    target_ += -right() * (dxPixels * perPixel.x) + up() * (dyPixels * perPixel.y);
    keepWithinReach(before);
}

void CameraController::dollyToCursor(float steps, glm::vec2 cursorPixel, glm::vec2 viewport) {
    if (!usable(viewport)) return;
    const State before = state();
    const float wanted = distance_ * std::pow(tuning_.dollyFactor, steps);
    const float next = std::clamp(wanted, sceneRadius_ * kMinDistanceOfRadius, sceneRadius_ * kMaxDistanceOfRadius);
    const float f = next / distance_;
    // The point Q under the cursor is target + offset. The view of the target plane scales by f, so the
    // cursor's offset becomes f * offset: a new target of Q - f * offset keeps Q under it. The eye then moves
    // along the line towards Q (eye' - Q = f (eye - Q)).
    const glm::vec2 o = planeOffset(cursorPixel, viewport);
    target_ += (1.0f - f) * (right() * o.x + up() * o.y);
    distance_ = next;
    keepWithinReach(before);
}

void CameraController::fly(float dtSeconds, glm::vec3 movement, glm::vec2 lookPixels, float speed) {
    const State before = state();
    if (glm::length(movement) > 1.0f) movement = glm::normalize(movement);
    target_ += (right() * movement.x + up() * movement.y + forward() * movement.z) * (speed * dtSeconds);
    // Mouse look: the same signs as a drag in orbit(), which here turn the view with the mouse (right looks
    // right, up looks up) because the pivot is the eye.
    const float k = tuning_.lookRadiansPerPixel;
    turn(-lookPixels.x * k, -lookPixels.y * k, true);
    keepWithinReach(before);
}

void CameraController::frameAll(const scene::Bounds& bounds, float aspect) {
    sceneCentre_ = bounds.empty() ? glm::vec3(0) : bounds.center();
    sceneRadius_ = bounds.empty() || bounds.radius() <= 0 ? 1.0f : bounds.radius();
    target_ = sceneCentre_;
    distance_ = scene::frameDistance(sceneRadius_, fovY_, aspect);  // a moved view: the image's aspect
}

void CameraController::reset() { restore(initial_); }

void CameraController::toggleProjection() {
    projection_ = projection_ == scene::Projection::Perspective ? scene::Projection::Orthographic
                                                                : scene::Projection::Perspective;
}

CameraController::State CameraController::state() const {
    return {target_, orientation_, distance_, fovY_, projection_};
}

void CameraController::restore(const State& s) {
    target_ = s.target;
    orientation_ = s.orientation;
    distance_ = s.distance;
    fovY_ = s.fovY;
    projection_ = s.projection;
}

void CameraController::renormalise() { orientation_ = glm::normalize(orientation_); }

void CameraController::keepWithinReach(const State& before) {
    const auto within = [](glm::vec3 p) {
        return glm::all(glm::lessThanEqual(glm::abs(p), glm::vec3(scene::kMaxWorldCoordinate)));  // NaN: false
    };
    if (!within(target_) || !within(eye())) restore(before);
}

}  // namespace prism::interact
