// CameraController: every interaction checked where the user sees it, in pixels (scene::projectToPixel).
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include <glm/gtc/matrix_transform.hpp>

#include "interact/camera_controller.h"
#include "scene/camera.h"

namespace prism::interact {
namespace {

using scene::Camera;
using scene::Projection;

constexpr uint32_t kW = 1280, kH = 720;
const glm::vec2 kViewport(kW, kH);
const glm::vec2 kCentre(kW / 2.0f, kH / 2.0f);

// A unit cube about the origin: targets of cameras aimed at the origin stay there.
scene::Bounds unitBounds() {
    scene::Bounds b;
    b.extend(glm::vec3(-1));
    b.extend(glm::vec3(1));
    return b;
}

scene::Bounds testBounds() {
    scene::Bounds b;
    b.extend(glm::vec3(-1, 0, -2));
    b.extend(glm::vec3(3, 1, 0));
    return b;
}

glm::vec2 pixelOf(const Camera& c, glm::vec3 p) { return scene::projectToPixel(c, p, kW, kH).pixel; }

void expectNear(glm::vec2 a, glm::vec2 b, float eps, const char* what = "") {
    EXPECT_NEAR(a.x, b.x, eps) << what;
    EXPECT_NEAR(a.y, b.y, eps) << what;
}
void expectNear(glm::vec3 a, glm::vec3 b, float eps, const char* what = "") {
    EXPECT_NEAR(a.x, b.x, eps) << what;
    EXPECT_NEAR(a.y, b.y, eps) << what;
    EXPECT_NEAR(a.z, b.z, eps) << what;
}
void expectNear(const glm::mat4& a, const glm::mat4& b, float eps) {
    for (int i = 0; i < 4; ++i)
        for (int k = 0; k < 4; ++k) EXPECT_NEAR(a[i][k], b[i][k], eps) << "column " << i << " row " << k;
}

glm::vec3 forwardOf(const Camera& c) { return -glm::normalize(glm::vec3(c.world[2])); }

// The point of the plane through `planePoint` facing the camera that lands on `pixel`, found by unprojecting
// with the camera's own matrices (in double), independently of the controller's arithmetic.
glm::vec3 planePointUnder(const Camera& c, glm::vec2 pixel, glm::vec3 planePoint) {
    const glm::dmat4 clipToWorld = glm::inverse(glm::dmat4(scene::projectionMatrix(c, float(kW) / float(kH))) *
                                                glm::dmat4(scene::viewMatrix(c)));
    const glm::dvec2 ndc(pixel.x / kW * 2.0 - 1.0, pixel.y / kH * 2.0 - 1.0);
    auto at = [&](double depth) {
        const glm::dvec4 p = clipToWorld * glm::dvec4(ndc, depth, 1);
        return glm::dvec3(p) / p.w;
    };
    const glm::dvec3 a = at(1.0), dir = at(0.5) - a;  // near plane, and a point further along the ray
    const glm::dvec3 f(forwardOf(c));
    const double t = glm::dot(glm::dvec3(planePoint) - a, f) / glm::dot(dir, f);
    return glm::vec3(a + dir * t);
}

CameraController controllerAt(Projection projection) {
    CameraController c = CameraController::fromCamera(scene::orbitCamera({1, 0.5f, -1}, 30, 70, 6), testBounds());
    c.setProjection(projection);
    return c;
}

// Rotation part orthonormal and right-handed, everything finite.
void expectRigid(const Camera& c) {
    const glm::mat3 r(c.world);
    const glm::mat3 rrt = r * glm::transpose(r);
    for (int i = 0; i < 3; ++i)
        for (int k = 0; k < 3; ++k) ASSERT_NEAR(rrt[i][k], i == k ? 1.0f : 0.0f, 1e-5f);
    ASSERT_NEAR(glm::determinant(r), 1.0f, 1e-5f);
    for (int i = 0; i < 4; ++i)
        for (int k = 0; k < 4; ++k) ASSERT_TRUE(std::isfinite(c.world[i][k]));
}

TEST(CameraController, FromCameraReproducesTheCamera) {
    const scene::Bounds b = testBounds();
    const Camera cameras[] = {
        scene::lookAtCamera({4, 3, 5}, {0, 0, 0}),
        scene::lookAtCamera({1, 8, 0}, {1, 0, 0}),   // straight down
        scene::lookAtCamera({0, 0, 0}, {0, 0, -1}),  // from inside the bounds
        scene::lookAtCamera({0, 0, -9}, {0, 0, -20}),  // facing away from the bounds
        scene::orbitCamera(b.center(), 30, 70, 6),
        scene::orbitCamera({2, -1, 3}, 200, 170, 2.5f),
        scene::frameBounds(b),
    };
    for (const Camera& c : cameras) {
        SCOPED_TRACE(c.name);
        const CameraController ctrl = CameraController::fromCamera(c, b);
        const Camera back = ctrl.camera();
        expectNear(back.world, c.world, 1e-5f);
        EXPECT_EQ(back.projection, c.projection);
        EXPECT_FLOAT_EQ(back.yfov, c.yfov);
        EXPECT_GT(ctrl.distance(), 0.0f);
        EXPECT_NEAR(std::abs(glm::length(ctrl.orientation()) - 1.0f), 0.0f, 1e-6f);
        // The target is straight ahead.
        expectNear(pixelOf(back, ctrl.target()), kCentre, 1e-3f);
    }
    // Ahead of the camera at the depth of the bounds' centre.
    const CameraController ahead = CameraController::fromCamera(cameras[0], b);
    EXPECT_NEAR(ahead.distance(), glm::dot(b.center() - glm::vec3(4, 3, 5), forwardOf(cameras[0])), 1e-5f);
    // Bounds behind the camera: the distance to them instead.
    EXPECT_NEAR(CameraController::fromCamera(cameras[3], b).distance(), glm::length(b.center() - glm::vec3(0, 0, -9)),
                1e-5f);
}

// Until it moves, the controller renders the camera it came from, exactly (the window's first frames are the
// headless render's); once moved, a lookAtCamera whose numbers it keeps (scene::Camera::lookAt), so that a saved
// view loads back bit for bit. Moved back (reset), the camera it came from again.
TEST(CameraController, UnmovedItIsTheCameraItCameFromMovedALookAtCamera) {
    const scene::Bounds b = testBounds();
    Camera c = scene::orbitCamera(b.center(), 30, 70, 6);
    c.znear = 0.37f;
    CameraController ctrl = CameraController::fromCamera(c, b);
    Camera same = ctrl.camera();
    EXPECT_EQ(same.world, c.world);
    EXPECT_EQ(same.znear, 0.37f);
    ctrl.orbit(25, -10, kViewport);
    const Camera moved = ctrl.camera();
    EXPECT_NE(moved.world, c.world);
    ASSERT_TRUE(moved.lookAt.has_value());
    const auto& l = *moved.lookAt;
    EXPECT_EQ(scene::lookAtCamera(l[0], l[1], l[2]).world, moved.world);
    EXPECT_EQ(l[2], glm::vec3(0, 1, 0));  // a turntable view has no roll: up is +Y, which a file keeps exactly
    ctrl.reset();
    EXPECT_EQ(ctrl.camera().world, c.world);
}

TEST(CameraController, FromCameraKeepsProjectionSettingsAndDropsScale) {
    Camera c = scene::lookAtCamera({0, 1, 8}, {0, 0, 0});
    c.name = "gltf-camera";
    c.aspectRatio = 1.5f;
    c.yfov = 0.6f;
    Camera scaled = c;
    scaled.world = c.world * glm::scale(glm::mat4(1.0f), glm::vec3(2, 3, 0.5f));
    const Camera back = CameraController::fromCamera(scaled, testBounds()).camera();
    EXPECT_EQ(back.name, "gltf-camera");
    EXPECT_EQ(back.aspectRatio, 1.5f);
    EXPECT_EQ(back.yfov, 0.6f);
    expectNear(scene::viewMatrix(back), scene::viewMatrix(scaled), 1e-5f);
    // Moved, the view is the user's, in the image's aspect, as a saved scene file (which has no aspect ratio)
    // renders it; frame-all frames for the image's aspect too.
    CameraController moved = CameraController::fromCamera(c, testBounds());
    moved.toggleProjection();
    EXPECT_EQ(moved.camera().aspectRatio, 0.0f);
    CameraController framed = CameraController::fromCamera(c, testBounds());
    framed.frameAll(testBounds(), 0.5f);
    EXPECT_EQ(framed.camera().aspectRatio, 0.0f);
    EXPECT_FLOAT_EQ(framed.distance(), scene::frameDistance(testBounds().radius(), 0.6f, 0.5f));

    // Orthographic: the half height survives the trip, and the frame with it.
    Camera ortho = c;
    ortho.projection = Projection::Orthographic;
    ortho.ymag = 2.5f;
    const Camera orthoBack = CameraController::fromCamera(ortho, testBounds()).camera();
    EXPECT_EQ(orthoBack.projection, Projection::Orthographic);
    EXPECT_NEAR(orthoBack.ymag, 2.5f, 1e-5f);
    expectNear(orthoBack.world, ortho.world, 1e-5f);
}

TEST(CameraController, ClipPlanesKeepTheSceneVisible) {
    const scene::Bounds b = testBounds();
    for (Projection p : {Projection::Perspective, Projection::Orthographic}) {
        CameraController ctrl = controllerAt(p);
        // Perspective: until the eye enters the sphere. Orthographic: however far it zooms in, the camera stays
        // outside.
        const int zooms = p == Projection::Perspective ? 2 : 4;
        for (int i = 0; i < zooms; ++i) {
            SCOPED_TRACE(i);
            const Camera c = ctrl.camera();
            const glm::vec3 f = forwardOf(c), eye(c.world[3]);
            EXPECT_GT(c.znear, 0.0f);
            EXPECT_LT(c.znear, glm::dot(b.center() - eye, f) - b.radius());  // the whole sphere beyond near
            // The sphere's nearest and furthest points are inside the depth range (reversed Z: 1 near, 0 far).
            for (float s : {-1.0f, 1.0f}) {
                const scene::PixelPoint px = scene::projectToPixel(c, b.center() + s * b.radius() * f, kW, kH);
                EXPECT_TRUE(px.inFront);
                EXPECT_GT(px.depth, 0.0f);
                EXPECT_LT(px.depth, 1.0f);
            }
            ctrl.dollyToCursor(2, kCentre, kViewport);
        }
    }
}

TEST(CameraController, TurntableKeepsTheTargetCentredAndTheDistance) {
    CameraController ctrl = controllerAt(Projection::Perspective);
    const glm::vec3 target = ctrl.target();
    const float distance = ctrl.distance();
    const glm::vec2 drags[] = {{10, 0}, {0, 10}, {-250, 40}, {77, -130}, {1000, 3}};
    for (glm::vec2 d : drags) {
        ctrl.orbit(d.x, d.y, kViewport);
        const Camera c = ctrl.camera();
        expectNear(ctrl.target(), target, 1e-6f);
        EXPECT_NEAR(ctrl.distance(), distance, 1e-6f);
        EXPECT_NEAR(glm::length(glm::vec3(c.world[3]) - target), distance, 1e-4f);
        expectNear(pixelOf(c, target), kCentre, 1e-3f);
        EXPECT_NEAR(ctrl.right().y, 0.0f, 1e-5f);  // no roll creeps in
    }
}

TEST(CameraController, TurntableMovesTheSceneWithTheCursor) {
    // A point between the eye and the target: the side of the scene facing the viewer.
    for (glm::vec2 drag : {glm::vec2(20, 0), glm::vec2(-20, 0), glm::vec2(0, 20), glm::vec2(0, -20)}) {
        CameraController ctrl = controllerAt(Projection::Perspective);
        const glm::vec3 front = 0.5f * (ctrl.eye() + ctrl.target());
        ctrl.orbit(drag.x, drag.y, kViewport);
        const glm::vec2 moved = pixelOf(ctrl.camera(), front) - kCentre;
        EXPECT_GT(glm::dot(moved, drag), 0.0f) << drag.x << ", " << drag.y;
        EXPECT_LT(std::abs(moved.x * drag.y - moved.y * drag.x), 0.05f * glm::length(moved) * glm::length(drag));
    }
    // Half the viewport height is a quarter turn.
    CameraController ctrl = CameraController::fromCamera(scene::orbitCamera({0, 0, 0}, 0, 90, 5), unitBounds());
    ctrl.orbit(kH / 2.0f, 0, kViewport);
    expectNear(ctrl.eye(), {-5, 0, 0}, 1e-4f);
}

TEST(CameraController, TurntablePitchStopsShortOfThePoles) {
    const float margin = glm::radians(0.5f);
    for (float dy : {500.0f, -500.0f, 5000.0f, -5000.0f}) {
        SCOPED_TRACE(dy);
        CameraController ctrl = CameraController::fromCamera(scene::orbitCamera({0, 0, 0}, 40, 90, 5), unitBounds());
        const glm::vec3 side = glm::normalize(glm::vec3(ctrl.eye().x, 0, ctrl.eye().z));
        // In one drag and in many small ones.
        CameraController steps = ctrl;
        ctrl.orbit(0, dy, kViewport);
        for (int i = 0; i < 100; ++i) steps.orbit(0, dy / 100, kViewport);
        for (const CameraController* c : {&ctrl, &steps}) {
            const glm::vec3 f = c->forward();
            // Dragging down lifts the camera: it looks down at the target.
            EXPECT_EQ(f.y < 0, dy > 0);
            const float offPole = std::acos(std::min(1.0f, std::abs(f.y)));
            EXPECT_GT(offPole, margin * 0.98f);
            EXPECT_LT(offPole, margin * 1.02f);
            // Not over the pole: still on the side it started from, upright, no roll.
            const glm::vec3 eye = c->eye();
            EXPECT_GT(glm::dot(glm::vec3(eye.x, 0, eye.z), side), 0.0f);
            EXPECT_GT(c->up().y, 0.0f);
            EXPECT_NEAR(c->right().y, 0.0f, 1e-5f);
            expectNear(pixelOf(c->camera(), c->target()), kCentre, 1e-3f);
        }
        // And back down from the pole.
        ctrl.orbit(0, -std::copysign(kH / 4.0f, dy), kViewport);
        EXPECT_NEAR(std::acos(std::abs(ctrl.forward().y)), glm::radians(45.0f) + margin, 1e-3f);
    }
    // A camera that starts on the pole (look-at straight down) turns without flipping and pitches off it.
    CameraController down = CameraController::fromCamera(scene::lookAtCamera({0, 5, 0}, {0, 0, 0}), testBounds());
    down.orbit(100, 0, kViewport);
    EXPECT_NEAR(down.forward().y, -1.0f, 1e-5f);
    down.orbit(0, -50, kViewport);
    EXPECT_GT(down.forward().y, -0.99f);
    expectRigid(down.camera());

    // A rolled camera (an arcball drag leaves roll) pitches about the horizontal axis, so the clamp still holds
    // at the same angle and the target stays centred.
    CameraController rolled = CameraController::fromCamera(scene::orbitCamera({0, 0, 0}, 0, 90, 5), unitBounds());
    rolled.arcball({900, 200}, {700, 600}, kViewport);
    ASSERT_GT(std::abs(rolled.right().y), 0.05f);
    rolled.orbit(0, 5000, kViewport);
    EXPECT_NEAR(std::acos(-rolled.forward().y), margin, 1e-3f);
    expectNear(pixelOf(rolled.camera(), rolled.target()), kCentre, 1e-3f);
    expectRigid(rolled.camera());
}

TEST(CameraController, RandomOperationsKeepARigidCamera) {
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> px(-300, 300), pos(0, 1), steps(-2, 2);
    CameraController ctrl = controllerAt(Projection::Perspective);
    for (int i = 0; i < 1000; ++i) {
        switch (rng() % 7) {
            case 0: ctrl.orbit(px(rng), px(rng), kViewport); break;
            case 1: ctrl.arcball(pos(rng) * kViewport, pos(rng) * kViewport, kViewport); break;
            case 2: ctrl.pan(px(rng), px(rng), kViewport); break;
            case 3: ctrl.dollyToCursor(steps(rng), pos(rng) * kViewport, kViewport); break;
            case 4: ctrl.fly(0.016f, {steps(rng), steps(rng), steps(rng)}, {px(rng), px(rng)}, 3); break;
            case 5: ctrl.toggleProjection(); break;
            default: ctrl.frameAll(testBounds(), 16.0f / 9.0f); break;
        }
        ASSERT_NEAR(glm::length(ctrl.orientation()), 1.0f, 1e-5f) << i;
        ASSERT_GT(ctrl.distance(), 0.0f);
        ASSERT_TRUE(std::isfinite(ctrl.distance()));
        const Camera c = ctrl.camera();
        expectRigid(c);
        if (testing::Test::HasFatalFailure()) FAIL() << "after operation " << i;
        ASSERT_GT(c.znear, 0.0f) << i;
        ASSERT_TRUE(std::isfinite(c.znear)) << i;
        if (c.projection == Projection::Orthographic) {
            ASSERT_GT(c.zfar, c.znear) << i;
        }
    }
}

// The ball point under `pixel`: Bell's trackball, radius half the smaller viewport side (as documented).
glm::vec3 ballPoint(glm::vec2 pixel) {
    const float r = 0.5f * std::min(kViewport.x, kViewport.y);
    const glm::vec2 p((pixel.x - kCentre.x) / r, (kCentre.y - pixel.y) / r);
    const float d2 = glm::dot(p, p);
    return glm::normalize(glm::vec3(p, d2 <= 0.5f ? std::sqrt(1 - d2) : 0.5f / std::sqrt(d2)));
}

TEST(CameraController, ArcballWithoutMovementChangesNothing) {
    CameraController ctrl = controllerAt(Projection::Perspective);
    const Camera before = ctrl.camera();
    for (glm::vec2 p : {kCentre, glm::vec2(10, 700), glm::vec2(1279, 0)}) ctrl.arcball(p, p, kViewport);
    expectNear(ctrl.camera().world, before.world, 0.0f);
}

TEST(CameraController, ArcballTurnsTheBallPointUnderTheCursorToTheDestination) {
    const glm::vec2 drags[][2] = {{{740, 360}, {840, 410}}, {{640, 360}, {600, 200}}, {{300, 100}, {1200, 650}}};
    for (Projection projection : {Projection::Perspective, Projection::Orthographic}) {
        for (const auto& drag : drags) {
            CameraController ctrl = controllerAt(projection);
            const Camera before = ctrl.camera();
            // The ball is centred on the target with the radius of the viewport's half height at the target plane.
            const float ballRadius = ctrl.distance() * std::tan(ctrl.fovY() / 2);
            const glm::mat3 r0(before.world);
            const glm::vec3 p = ctrl.target() + r0 * (ballRadius * ballPoint(drag[0]));
            const glm::vec3 target = ctrl.target();
            ctrl.arcball(drag[0], drag[1], kViewport);
            const Camera after = ctrl.camera();
            // About the target: it stays put and centred.
            expectNear(ctrl.target(), target, 1e-6f);
            expectNear(pixelOf(after, target), kCentre, 1e-3f);
            // In view space the point has turned exactly onto the ball point under the destination.
            expectNear(glm::transpose(glm::mat3(after.world)) * (p - target) / ballRadius, ballPoint(drag[1]), 1e-5f);
            // On screen it moves the way of the drag. A parallel projection of the ball's sphere part (inside
            // 1 / sqrt(2) of its radius) puts it exactly under the cursor, before and after.
            const glm::vec2 from = pixelOf(before, p), to = pixelOf(after, p);
            const glm::vec2 moved = to - from, dragged = drag[1] - drag[0];
            EXPECT_GT(glm::dot(moved, dragged), 0.7f * glm::length(moved) * glm::length(dragged));
            if (projection == Projection::Orthographic) {
                EXPECT_LT(glm::distance(to, drag[1]), 0.5f * glm::distance(from, drag[1]));
                auto onSphere = [](glm::vec2 px) { return glm::distance(px, kCentre) <= kH / 2.0f * std::sqrt(0.5f); };
                if (onSphere(drag[0])) {
                    expectNear(from, drag[0], 1e-2f, "ortho from");
                    if (onSphere(drag[1])) expectNear(to, drag[1], 1e-2f, "ortho to");
                }
            }
        }
    }
}

TEST(CameraController, PanMovesTheTargetPlanePointUnderTheCursorByTheDrag) {
    for (Projection projection : {Projection::Perspective, Projection::Orthographic}) {
        for (glm::vec2 cursor : {kCentre, glm::vec2(100, 80), glm::vec2(1200, 650)}) {
            for (glm::vec2 drag : {glm::vec2(37, -21), glm::vec2(-300, 150)}) {
                CameraController ctrl = controllerAt(projection);
                const Camera before = ctrl.camera();
                const glm::vec3 q = planePointUnder(before, cursor, ctrl.target());
                const glm::quat orientation = ctrl.orientation();
                const float distance = ctrl.distance();
                ctrl.pan(drag.x, drag.y, kViewport);
                const glm::vec2 p0 = pixelOf(before, q), p1 = pixelOf(ctrl.camera(), q);
                expectNear(p0, cursor, 1e-2f, "unprojection");
                expectNear(p1 - p0, drag, 1e-3f, projection == Projection::Perspective ? "perspective" : "ortho");
                EXPECT_EQ(ctrl.distance(), distance);
                EXPECT_EQ(ctrl.orientation(), orientation);
            }
        }
    }
}

TEST(CameraController, DollyKeepsTheTargetPlanePointUnderTheCursor) {
    for (Projection projection : {Projection::Perspective, Projection::Orthographic}) {
        for (glm::vec2 cursor : {kCentre, glm::vec2(200, 150), glm::vec2(1250, 700)}) {
            for (float steps : {1.0f, -2.0f, 3.5f}) {
                CameraController ctrl = controllerAt(projection);
                const Camera before = ctrl.camera();
                const glm::vec3 q = planePointUnder(before, cursor, ctrl.target());
                const float distance = ctrl.distance();
                ctrl.dollyToCursor(steps, cursor, kViewport);
                const Camera after = ctrl.camera();
                EXPECT_NEAR(ctrl.distance(), distance * std::pow(ctrl.tuning().dollyFactor, steps), 1e-5f);
                expectNear(pixelOf(after, q) - pixelOf(before, q), glm::vec2(0), 1e-3f,
                           projection == Projection::Perspective ? "perspective" : "ortho");
                if (projection == Projection::Orthographic) {
                    EXPECT_NEAR(after.ymag / before.ymag, ctrl.distance() / distance, 1e-5f);
                }
            }
        }
    }
    // Positive steps zoom in: things grow on screen.
    CameraController ctrl = controllerAt(Projection::Perspective);
    const glm::vec3 side = ctrl.target() + ctrl.right() * 0.5f;
    const float before = glm::distance(pixelOf(ctrl.camera(), side), kCentre);
    ctrl.dollyToCursor(2, kCentre, kViewport);
    EXPECT_LT(ctrl.distance(), 6.0f);
    EXPECT_GT(glm::distance(pixelOf(ctrl.camera(), side), kCentre), before * 1.2f);
}

TEST(CameraController, FrameAllFitsTheBoundingSphere) {
    scene::Bounds b;
    b.extend(glm::vec3(5, 5, 5));
    b.extend(glm::vec3(9, 6, 7));
    for (Projection projection : {Projection::Perspective, Projection::Orthographic}) {
        for (float aspect : {16.0f / 9.0f, 1.0f, 0.5f}) {
            const uint32_t w = uint32_t(std::lround(720 * aspect)), h = 720;
            CameraController ctrl = controllerAt(projection);
            ctrl.orbit(123, -45, kViewport);
            const glm::quat orientation = ctrl.orientation();
            ctrl.frameAll(b, aspect);
            EXPECT_EQ(ctrl.orientation(), orientation);
            expectNear(ctrl.target(), b.center(), 1e-6f);
            const Camera c = ctrl.camera();
            float extent = 0;
            for (int i = 0; i < 64; ++i)
                for (int k = 0; k < 32; ++k) {
                    const float th = float(i) / 64 * 6.2831853f, ph = (float(k) + 0.5f) / 32 * 3.14159265f;
                    const glm::vec3 p = b.center() + b.radius() * glm::vec3(std::sin(ph) * std::cos(th), std::cos(ph),
                                                                              std::sin(ph) * std::sin(th));
                    const scene::PixelPoint px = scene::projectToPixel(c, p, w, h);
                    ASSERT_TRUE(px.inFront);
                    ASSERT_GT(px.depth, 0.0f);
                    ASSERT_LT(px.depth, 1.0f);
                    const float nx = std::abs(px.pixel.x / float(w) * 2 - 1), ny = std::abs(px.pixel.y / float(h) * 2 - 1);
                    EXPECT_LE(nx, 1.0f);
                    EXPECT_LE(ny, 1.0f);
                    extent = std::max({extent, nx, ny});
                }
            EXPECT_GT(extent, 0.85f) << aspect;  // tight in the limiting direction
        }
    }
}

TEST(CameraController, ToggleProjectionKeepsTheTargetPlane) {
    for (glm::vec2 cursor : {kCentre, glm::vec2(100, 80), glm::vec2(1150, 600)}) {
        CameraController ctrl = controllerAt(Projection::Perspective);
        ctrl.orbit(40, 30, kViewport);
        const Camera persp = ctrl.camera();
        const glm::vec3 q = planePointUnder(persp, cursor, ctrl.target());
        ctrl.toggleProjection();
        EXPECT_EQ(ctrl.projection(), Projection::Orthographic);
        const Camera ortho = ctrl.camera();
        EXPECT_EQ(ortho.projection, Projection::Orthographic);
        expectNear(pixelOf(ortho, q), pixelOf(persp, q), 1e-2f);
        expectNear(pixelOf(ortho, q), cursor, 1e-2f);
        ctrl.toggleProjection();
        expectNear(ctrl.camera().world, persp.world, 0.0f);
    }
}

TEST(CameraController, FlyMovesTheEyeAlongItsAxes) {
    CameraController ctrl = controllerAt(Projection::Perspective);
    const glm::vec3 eye = ctrl.eye(), f = ctrl.forward(), r = ctrl.right(), u = ctrl.up();
    const float distance = ctrl.distance();
    ctrl.fly(0.5f, {0, 0, 1}, {0, 0}, 4);
    expectNear(glm::vec3(ctrl.camera().world[3]), eye + 2.0f * f, 1e-5f);
    EXPECT_EQ(ctrl.distance(), distance);
    expectNear(ctrl.target(), ctrl.eye() + distance * f, 1e-5f);
    ctrl.fly(0.25f, {-1, 0, 0}, {0, 0}, 4);  // A: left
    ctrl.fly(0.25f, {0, 1, 0}, {0, 0}, 4);   // E: up
    expectNear(ctrl.eye(), eye + 2.0f * f - r + u, 1e-5f);
    // Diagonals are not faster.
    const glm::vec3 start = ctrl.eye();
    ctrl.fly(1, {1, 1, 1}, {0, 0}, 2);
    EXPECT_NEAR(glm::distance(ctrl.eye(), start), 2.0f, 1e-5f);

    // Mouse look turns about the eye: right looks right, up looks up.
    const glm::vec3 lookFrom = ctrl.eye(), f0 = ctrl.forward(), r0 = ctrl.right();
    ctrl.fly(0.016f, {0, 0, 0}, {50, 0}, 1);
    expectNear(ctrl.eye(), lookFrom, 1e-5f);
    EXPECT_GT(glm::dot(ctrl.forward(), r0), 0.1f);
    EXPECT_NEAR(ctrl.forward().y, f0.y, 1e-5f);
    ctrl.fly(0.016f, {0, 0, 0}, {0, -50}, 1);
    EXPECT_GT(ctrl.forward().y, f0.y + 0.1f);
    EXPECT_EQ(ctrl.distance(), distance);
    expectNear(ctrl.target(), ctrl.eye() + distance * ctrl.forward(), 1e-5f);
    // The pole clamp holds here too.
    ctrl.fly(0.016f, {0, 0, 0}, {0, -100000}, 1);
    EXPECT_NEAR(std::acos(ctrl.forward().y), ctrl.tuning().poleMarginRadians, 1e-3f);
    EXPECT_GT(ctrl.up().y, 0.0f);
}

TEST(CameraController, ResetAndSetFromCamera) {
    const Camera start = scene::orbitCamera({1, 0.5f, -1}, 30, 70, 6);
    CameraController ctrl = CameraController::fromCamera(start, testBounds());
    ctrl.orbit(100, 50, kViewport);
    ctrl.pan(30, 30, kViewport);
    ctrl.dollyToCursor(3, {100, 100}, kViewport);
    ctrl.toggleProjection();
    ctrl.reset();
    EXPECT_EQ(ctrl.projection(), Projection::Perspective);
    expectNear(ctrl.camera().world, start.world, 1e-5f);
    // A new camera (cycling the glTF cameras) is also the new reset state.
    const Camera other = scene::lookAtCamera({-3, 2, 4}, {0, 0, 0});
    ctrl.setFromCamera(other, testBounds());
    expectNear(ctrl.camera().world, other.world, 1e-5f);
    ctrl.orbit(-80, 20, kViewport);
    ctrl.reset();
    expectNear(ctrl.camera().world, other.world, 1e-5f);
}

TEST(CameraController, EmptyViewportIsIgnored) {
    CameraController ctrl = controllerAt(Projection::Perspective);
    const Camera before = ctrl.camera();
    ctrl.orbit(10, 10, {0, 0});
    ctrl.arcball({1, 1}, {5, 5}, {0, 720});
    ctrl.pan(10, 10, {1280, 0});
    ctrl.dollyToCursor(1, {1, 1}, {0, 0});
    expectNear(ctrl.camera().world, before.world, 0.0f);
}

TEST(CameraController, AMoveBeyondTheWorldsReachIsNotMade) {
    // A pan, a dolly towards a far-off cursor or a fly that would take the eye or target past 1e18 (where a scene
    // file cannot place them: the save would not load) leaves the camera as it was; a move within reach after
    // it still works.
    CameraController ctrl = CameraController::fromCamera(scene::lookAtCamera({0, 0, 5}, {0, 0, 0}), testBounds());
    const Camera before = ctrl.camera();
    ctrl.pan(1e30f, 1e30f, {1280, 720});
    ctrl.dollyToCursor(1, {1e30f, 5}, {1280, 720});
    ctrl.fly(1, {0, 0, 1}, {0, 0}, 1e30f);
    EXPECT_EQ(ctrl.camera().world, before.world);
    ctrl.pan(10, 0, {1280, 720});
    EXPECT_NE(ctrl.camera().world, before.world);
}

}  // namespace
}  // namespace prism::interact
