// CameraController: the interactive camera of the window mode, driven by pixel inputs (mouse drags, wheel steps,
// fly keys). CPU only; the window turns GLFW events into these calls and renders camera() every frame.
//
// State: a target (the pivot), the camera-to-world rotation as a unit quaternion, the distance from the eye to
// the target along the view direction, the projection and the vertical field of view. The eye is derived:
// eye = target - forward * distance. Keeping the rotation a quaternion (not Euler angles) lets turntable,
// arcball and fly compose in any order without gimbal lock, and renormalising after each step keeps it a
// rotation however many steps are taken.
//
// The "target plane" is the plane through the target facing the camera. The orthographic half height is
// distance * tan(fovY / 2): the target plane is framed alike in both projections, so toggling keeps it, and
// zooming an orthographic view is a dolly too.
//
// Pixel conventions are scene::projectToPixel's: (0, 0) the top-left corner, y down; `viewport` is (width,
// height) in pixels. Calls with an empty viewport do nothing.
#pragma once
#include <optional>
#include <string>

#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>

#include "scene/model.h"

namespace prism::interact {

// How far inputs move the camera. The defaults suit a mouse on a desktop window.
struct ControllerTuning {
    float orbitRadiansPerHeight = 3.14159265f;  // a drag over the viewport height turns the view 180 degrees
    float lookRadiansPerPixel = 0.003f;         // fly mode mouse look
    float dollyFactor = 0.85f;                  // distance multiplier per wheel step (< 1: positive steps zoom in)
    float poleMarginRadians = 0.00872665f;      // 0.5 degrees: how close turntable / fly pitch may get to +-Y
};

class CameraController {
public:
    CameraController() = default;

    // Takes over `camera` (eye and rotation from camera.world, scale dropped as scene::viewMatrix does). The
    // target is the point straight ahead at the depth of the bounds' centre; when that centre is not ahead
    // (by 1/1000 of the scene radius) the distance is |eye - centre|, and with the eye at the centre the scene
    // radius (1 for empty bounds, which count as a unit sphere at the origin). An orthographic camera's ymag
    // becomes the field of view that frames its target plane alike (fovY = 2 atan(ymag / distance), at most
    // 3 radians).
    // The result is also the state reset() returns to.
    static CameraController fromCamera(const scene::Camera& camera, const scene::Bounds& sceneBounds);
    void setFromCamera(const scene::Camera& camera, const scene::Bounds& sceneBounds);  // e.g. cycling glTF cameras

    // The camera to render: the camera of setFromCamera itself until a move; after one, world = translate(eye) *
    // rotation, the name and projection of the camera it came from, aspectRatio 0 (the image's); yfov = fovY; near from scene::defaultNear for the eye's distance to the scene bounds; an
    // infinite far plane for perspective. An orthographic camera sits outside the scene's bounding sphere
    // (pulled back along the view axis when the eye is inside it, which leaves a parallel image unchanged), so
    // that zooming in never clips the model against the near plane; its far plane reaches past the sphere.
    scene::Camera camera() const;

    // Turntable: a drag of (dx, dy) pixels yaws about world +Y and pitches about the view's horizontal axis (the
    // camera's local X when it has no roll), the scene following the cursor. Pitch stops poleMarginRadians
    // short of looking straight up or down, so the camera never passes over a pole. The target stays fixed.
    void orbit(float dxPixels, float dyPixels, glm::vec2 viewport);

    // Arcball (Shoemake's virtual trackball with Bell's sphere / hyperbola surface, radius half the smaller
    // viewport side, centred in the viewport): rotates about the target by the rotation that carries the
    // trackball point under `from` to the one under `to`, so the scene turns with the cursor. from == to:
    // no change.
    void arcball(glm::vec2 fromPixel, glm::vec2 toPixel, glm::vec2 viewport);

    // Moves eye and target in the target plane so that the target-plane point under the cursor follows it
    // exactly.
    void pan(float dxPixels, float dyPixels, glm::vec2 viewport);

    // Wheel: distance *= dollyFactor^steps (positive steps zoom in), the target-plane point under the cursor
    // staying under it (the eye moves along the line to that point; orthographic: the half height shrinks with
    // the distance). The distance stays within 1e-5..1e5 scene radii, where float precision still holds.
    void dollyToCursor(float steps, glm::vec2 cursorPixel, glm::vec2 viewport);

    // Fly: movement is (right, up, forward) in the camera's axes, e.g. D/A = +-x, E/Q = +-y, W/S = +-z; longer
    // than 1 it is shortened to 1, so diagonals are not faster. The eye moves by movement * speed * dt, then the
    // mouse look (pixels, as a drag) yaws about world +Y and pitches about the horizontal axis, with the pole
    // clamp of orbit(). The target moves with the eye, the distance is kept.
    void fly(float dtSeconds, glm::vec3 movement, glm::vec2 lookPixels, float speed);

    // Target = the centre, distance = scene::frameDistance for the bounding sphere (empty bounds: a unit sphere
    // at the origin), rotation unchanged, for `aspect`, the image's (a moved view has no aspect ratio of its own).
    // The bounds become the scene's for the clip planes.
    void frameAll(const scene::Bounds& bounds, float aspect);

    void reset();  // back to the state of fromCamera / setFromCamera
    void setProjection(scene::Projection projection) { projection_ = projection; }
    void toggleProjection();

    glm::vec3 target() const { return target_; }
    glm::vec3 eye() const;  // target - forward * distance (camera() may pull an orthographic eye back further)
    glm::quat orientation() const { return orientation_; }
    float distance() const { return distance_; }
    float fovY() const { return fovY_; }
    scene::Projection projection() const { return projection_; }
    glm::vec3 forward() const;  // world-space view direction (local -Z)
    glm::vec3 right() const;    // local +X
    glm::vec3 up() const;       // local +Y

    ControllerTuning& tuning() { return tuning_; }
    const ControllerTuning& tuning() const { return tuning_; }

private:
    struct State {
        glm::vec3 target{0};
        glm::quat orientation{1, 0, 0, 0};
        float distance = 1;
        float fovY = 0.7853981633974483f;
        scene::Projection projection = scene::Projection::Perspective;
        bool operator==(const State&) const = default;
    };
    State state() const;
    void restore(const State& s);

    // Half extents of the target plane's view for the viewport, in world units.
    glm::vec2 halfExtents(glm::vec2 viewport) const;
    // The offset from the target, in the target plane, of the point under `pixel` (x along right, y along up).
    glm::vec2 planeOffset(glm::vec2 pixel, glm::vec2 viewport) const;
    // Pitch about the view's horizontal axis by `pitch` (clamped at the poles), then yaw about world +Y by `yaw`;
    // the target stays put (orbit), or the eye does (fly, aboutEye).
    void turn(float yaw, float pitch, bool aboutEye);
    void renormalise();
    // A pan, dolly or fly that would take the eye or the target beyond scene::kMaxWorldCoordinate (where a scene
    // file cannot put them: a save would not load) is not made: back to `before`.
    void keepWithinReach(const State& before);

    glm::vec3 target_{0};
    glm::quat orientation_{1, 0, 0, 0};
    float distance_ = 1;
    float fovY_ = 0.7853981633974483f;
    scene::Projection projection_ = scene::Projection::Perspective;

    // Of the camera it came from, kept for camera().
    std::string name_;
    // The scene's bounding sphere, for the clip planes.
    glm::vec3 sceneCentre_{0};
    float sceneRadius_ = 1;

    State initial_;
    std::optional<scene::Camera> source_;  // the camera setFromCamera took, rendered as it is until a move
    ControllerTuning tuning_;
};

}  // namespace prism::interact
