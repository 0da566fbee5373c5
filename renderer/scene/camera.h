// Camera maths on scene::Camera: view and projection matrices for Vulkan, the orbit / look-at placements the
// scene file offers, automatic framing of a model's bounds, and projection of a point to pixels (for tests).
//
// Conventions: a camera looks down its local -Z with +Y up (glTF). Clip space is Vulkan's with REVERSED Z: the
// near plane has depth 1 and depth falls towards the far plane (0 at far, or towards 0 at infinity when
// zfar == 0), which spreads float depth precision evenly over distance; clear depth to 0 and test GREATER.
// NDC y points down in Vulkan, so the projection flips y: world +Y appears at the top of the image (row 0)
// with the standard viewport (y = 0, positive height). Neither matrix needs a flip anywhere else.
#pragma once
#include <cstdint>

#include <glm/glm.hpp>

#include "scene/model.h"

namespace prism::scene {

// `world` (a camera's) made rigid: the view direction (-Z) and the up vector (+Y, made perpendicular to it) as
// `world` transforms them, the right axis their cross product, the same origin. Scale and shear are dropped, a
// mirroring one too: glTF cameras have no scale, and deriving the right axis, rather than the forward one,
// from the other two had turned a camera under a scale of [-1, 1, 1] round to look backwards.
glm::mat4 rigidCameraWorld(const glm::mat4& world);

// World to view: the inverse of rigidCameraWorld(camera.world), so that the view never skews the image.
glm::mat4 viewMatrix(const Camera& camera);

// View to Vulkan clip space, reversed Z, y flipped (see above). The aspect is camera.aspectRatio when it is
// positive (a glTF camera that fixes its own), else imageAspect (width / height).
//   perspective: yfov, znear, zfar (0 = infinite far plane);
//   orthographic: half height ymag and half width ymag * aspect (xmag is not used): a scene file's camera,
//                 aspectRatio 0, keeps square pixels; a glTF one has aspectRatio xmag / ymag (scene/gltf.cpp),
//                 so its view is xmag wide, as the spec's projection; zfar <= znear gets a far plane
//                 kOrthoDefaultDepth beyond znear.
glm::mat4 projectionMatrix(const Camera& camera, float imageAspect);
inline constexpr float kOrthoDefaultDepth = 1000.0f;

// Whether two cameras give the same picture: the same world, and what projectionMatrix reads of them (the
// parameter of the projection in use, yfov or ymag; the aspect ratio; the planes). The other projection's
// parameter does not count: a scene file's perspective camera has the ymag that fits the models' bounds (for the
// window's switch to orthographic), so an edit of the models, or a save read back without them, is no new view.
// Names and the lookAt a camera was made from do not count either.
bool sameView(const Camera& a, const Camera& b);

// A camera at `eye` looking at `target`. `up` only picks the roll; when it is (nearly) parallel to the view
// direction, the roll continues the one an orbit with theta 0 has near the pole: looking straight down the
// image's up is -Z, looking straight up it is +Z (for up = +Y). eye == target looks down -Z.
Camera lookAtCamera(glm::vec3 eye, glm::vec3 target, glm::vec3 up = {0, 1, 0});

// A camera on a sphere about `target`, looking at it. Angles in degrees: theta is the azimuth about +Y with
// theta 0 putting the camera on +Z and theta 90 on +X; phi is the polar angle from +Y (0 above the target,
// 90 on the horizon, 180 below).
Camera orbitCamera(glm::vec3 target, float thetaDeg, float phiDeg, float radius, glm::vec3 up = {0, 1, 0});
glm::vec3 orbitEye(glm::vec3 target, float thetaDeg, float phiDeg, float radius);

// The framing defaults: a perspective camera 15 degrees above the horizon in front of the bounds (+Z side),
// the view a little from above as a photographer would take a product shot, with 5% of air around the
// bounding sphere.
inline constexpr float kFrameThetaDeg = 0.0f;
inline constexpr float kFramePhiDeg = 75.0f;
inline constexpr float kFrameMargin = 1.05f;
inline constexpr float kDefaultFovYDeg = 45.0f;

// The limits of a camera's numbers, for scene files and glTF cameras alike (the largest is kMaxWorldCoordinate,
// for the eye, near and far, and magnifications: squared distances beyond it leave float's range and a near or
// far of 1e20 rendered flat grey).
//   near >= kMinCameraNear: a near of 1e-10 clipped geometry and broke the sky (whose rays the composite then
//     unprojected from a point 1000 x near in front of the eye; render/composite.vert no longer does).
//   ymag, xmag >= kMinCameraMagnification: an ymag of 1e-9 rendered a broken image (a view 1e-9 high is below
//     float's resolution of positions of order 1).
//   yfov >= kMinCameraFovY (1e-4 degrees), for the same reason: a fovY of 1e-9 degrees drew half the image as
//     background, 1e-6 a few percent.
//   a glTF camera's aspectRatio within [kMinCameraAspect, 1 / kMinCameraAspect] when given: 1e-30 drew half.
inline constexpr float kMinCameraNear = 1e-6f;
inline constexpr float kMinCameraMagnification = 1e-6f;
inline constexpr float kMinCameraFovYDeg = 1e-4f;
inline constexpr float kMinCameraFovY = kMinCameraFovYDeg * 0.017453292519943295f;
inline constexpr float kMinCameraAspect = 1e-6f;

// Distance from the centre at which a sphere of `radius` just fits (times kFrameMargin) both the vertical field
// yfov (radians) and the horizontal field that yfov and `aspect` give.
float frameDistance(float radius, float yfov, float aspect);

// Near plane for an eye `distance` from the centre of a bounding sphere of `radius`: a quarter of the gap to the
// sphere, and at least a millionth of the larger of the two (the whole of it when the eye is inside the sphere,
// where a model may be at any distance: 1/1000 of the radius had clipped a cube 0.95 in front of the eye above a
// 2000-unit floor). With reversed Z and a float depth buffer a small near costs no depth precision; the far
// plane of a perspective camera is infinite.
float defaultNear(float distance, float radius);

// The default view of `bounds` (empty bounds: a unit sphere at the origin): orbit about the centre at
// (thetaDeg, phiDeg) at frameDistance, perspective yfov (radians), infinite far, aspectRatio 0.
Camera frameBounds(const Bounds& bounds, float aspect = 16.0f / 9.0f, float yfov = glm::radians(kDefaultFovYDeg),
                   float thetaDeg = kFrameThetaDeg, float phiDeg = kFramePhiDeg);

// Where `world` lands in a width x height image: pixel coordinates with (0, 0) the top-left corner of the
// top-left pixel (pixel centres at +0.5), and the reversed-Z depth. inFront is false for points behind the
// camera (their pixel is meaningless).
struct PixelPoint {
    glm::vec2 pixel{0};
    float depth = 0;
    bool inFront = false;
};
PixelPoint projectToPixel(const Camera& camera, glm::vec3 world, uint32_t width, uint32_t height);

}  // namespace prism::scene
