// Camera maths: placements, Vulkan clip space with reversed Z and y down, pixels, framing.
#include <gtest/gtest.h>

#include <cmath>

#include <glm/gtc/matrix_transform.hpp>

#include "scene/camera.h"

namespace prism::scene {
namespace {

constexpr uint32_t kW = 1280, kH = 720;

void expectNear(glm::vec3 a, glm::vec3 b, float eps = 1e-5f) {
    EXPECT_NEAR(a.x, b.x, eps);
    EXPECT_NEAR(a.y, b.y, eps);
    EXPECT_NEAR(a.z, b.z, eps);
}

Camera perspective(Camera c, float znear = 0.1f, float zfar = 0) {
    c.projection = Projection::Perspective;
    c.znear = znear;
    c.zfar = zfar;
    return c;
}

TEST(Camera, OrbitThetaZeroPhi90IsOnPlusZ) {
    const Camera c = orbitCamera({0, 0, 0}, 0, 90, 3);
    expectNear(glm::vec3(c.world[3]), {0, 0, 3});
    const PixelPoint centre = projectToPixel(c, {0, 0, 0}, kW, kH);
    ASSERT_TRUE(centre.inFront);
    EXPECT_NEAR(centre.pixel.x, kW / 2.0f, 1e-3f);
    EXPECT_NEAR(centre.pixel.y, kH / 2.0f, 1e-3f);
    // World +Y is up in the image (smaller row), +X to the right.
    const PixelPoint above = projectToPixel(c, {0, 1, 0}, kW, kH);
    EXPECT_LT(above.pixel.y, kH / 2.0f - 10);
    EXPECT_NEAR(above.pixel.x, kW / 2.0f, 1e-3f);
    const PixelPoint right = projectToPixel(c, {1, 0, 0}, kW, kH);
    EXPECT_GT(right.pixel.x, kW / 2.0f + 10);
    // Behind the camera.
    EXPECT_FALSE(projectToPixel(c, {0, 0, 4}, kW, kH).inFront);
}

TEST(Camera, OrbitAngles) {
    expectNear(orbitEye({0, 0, 0}, 90, 90, 2), {2, 0, 0});
    expectNear(orbitEye({0, 0, 0}, 180, 90, 2), {0, 0, -2});
    expectNear(orbitEye({1, 2, 3}, 0, 0, 2), {1, 4, 3});
    expectNear(orbitEye({0, 0, 0}, 0, 180, 2), {0, -2, 0});
    // From +X, looking at the origin: -Z is to the right.
    const Camera c = orbitCamera({0, 0, 0}, 90, 90, 3);
    expectNear(glm::vec3(c.world[3]), {3, 0, 0});
    EXPECT_GT(projectToPixel(c, {0, 0, -1}, kW, kH).pixel.x, kW / 2.0f + 10);
}

TEST(Camera, PerspectiveProjectsTheFieldOfViewToTheEdges) {
    Camera c = perspective(lookAtCamera({0, 0, 0}, {0, 0, -1}));
    c.yfov = glm::radians(90.0f);  // tan(45) = 1: at distance 2 the image spans y = -2..2
    const float aspect = float(kW) / float(kH);
    EXPECT_NEAR(projectToPixel(c, {0, 2, -2}, kW, kH).pixel.y, 0.0f, 1e-3f);
    EXPECT_NEAR(projectToPixel(c, {0, -2, -2}, kW, kH).pixel.y, float(kH), 1e-3f);
    EXPECT_NEAR(projectToPixel(c, {2 * aspect, 0, -2}, kW, kH).pixel.x, float(kW), 1e-2f);
    EXPECT_NEAR(projectToPixel(c, {-2 * aspect, 0, -2}, kW, kH).pixel.x, 0.0f, 1e-2f);
    // A camera's own aspect ratio wins over the image's.
    c.aspectRatio = 1.0f;
    EXPECT_NEAR(projectToPixel(c, {2, 0, -2}, kW, kH).pixel.x, float(kW), 1e-2f);
}

TEST(Camera, ReversedZ) {
    const Camera inf = perspective(lookAtCamera({0, 0, 0}, {0, 0, -1}), 0.1f, 0.0f);
    EXPECT_NEAR(projectToPixel(inf, {0, 0, -0.1f}, kW, kH).depth, 1.0f, 1e-6f);
    float previous = 1.0f;
    for (float d : {0.2f, 1.0f, 10.0f, 1000.0f, 1e6f}) {
        const float depth = projectToPixel(inf, {0, 0, -d}, kW, kH).depth;
        EXPECT_LT(depth, previous) << d;
        EXPECT_GT(depth, 0.0f) << d;
        previous = depth;
    }
    EXPECT_LT(previous, 1e-6f);  // towards 0 at infinity
    EXPECT_NEAR(projectToPixel(inf, {0, 0, -1}, kW, kH).depth, 0.1f, 1e-6f);  // n / distance

    const Camera finite = perspective(lookAtCamera({0, 0, 0}, {0, 0, -1}), 0.5f, 100.0f);
    EXPECT_NEAR(projectToPixel(finite, {0, 0, -0.5f}, kW, kH).depth, 1.0f, 1e-6f);
    EXPECT_NEAR(projectToPixel(finite, {0, 0, -100}, kW, kH).depth, 0.0f, 1e-6f);
    const float mid = projectToPixel(finite, {0, 0, -10}, kW, kH).depth;
    EXPECT_GT(mid, 0.0f);
    EXPECT_LT(mid, 1.0f);
}

TEST(Camera, Orthographic) {
    Camera c = lookAtCamera({0, 0, 10}, {0, 0, 0});
    c.projection = Projection::Orthographic;
    c.ymag = 2;
    c.znear = 1;
    c.zfar = 21;
    const float aspect = float(kW) / float(kH);
    EXPECT_NEAR(projectToPixel(c, {0, 2, 0}, kW, kH).pixel.y, 0.0f, 1e-3f);
    EXPECT_NEAR(projectToPixel(c, {0, -2, 0}, kW, kH).pixel.y, float(kH), 1e-3f);
    EXPECT_NEAR(projectToPixel(c, {2 * aspect, 0, 0}, kW, kH).pixel.x, float(kW), 1e-2f);
    // Parallel: the distance does not change the pixel.
    EXPECT_NEAR(projectToPixel(c, {0, 2, -5}, kW, kH).pixel.y, 0.0f, 1e-3f);
    // Reversed Z, linear: near 1, far 0.
    EXPECT_NEAR(projectToPixel(c, {0, 0, 9}, kW, kH).depth, 1.0f, 1e-6f);
    EXPECT_NEAR(projectToPixel(c, {0, 0, -11}, kW, kH).depth, 0.0f, 1e-6f);
    EXPECT_NEAR(projectToPixel(c, {0, 0, -1}, kW, kH).depth, 0.5f, 1e-6f);
    // No far plane given: a default depth range beyond near.
    c.zfar = 0;
    const float depth = projectToPixel(c, {0, 0, 0}, kW, kH).depth;
    EXPECT_GT(depth, 0.0f);
    EXPECT_LT(depth, 1.0f);
}

TEST(Camera, ViewMatrixIgnoresScaleInTheCameraTransform) {
    const Camera plain = lookAtCamera({1, 2, 5}, {0, 0, 0});
    Camera scaled = plain;
    scaled.world = plain.world * glm::scale(glm::mat4(1.0f), glm::vec3(2, 3, 0.5f));
    const glm::mat4 a = viewMatrix(plain), b = viewMatrix(scaled);
    for (int i = 0; i < 4; ++i)
        for (int k = 0; k < 4; ++k) EXPECT_NEAR(a[i][k], b[i][k], 1e-5f);
    // Orthonormal rotation part; the eye goes to the origin.
    const glm::mat3 r(b);
    const glm::mat3 rrt = r * glm::transpose(r);
    for (int i = 0; i < 3; ++i)
        for (int k = 0; k < 3; ++k) EXPECT_NEAR(rrt[i][k], i == k ? 1.0f : 0.0f, 1e-5f);
    expectNear(glm::vec3(b * glm::vec4(1, 2, 5, 1)), {0, 0, 0});
    EXPECT_GT(glm::determinant(r), 0.0f);
    // A mirroring parent does not flip the image either.
    Camera mirrored = plain;
    mirrored.world = plain.world * glm::scale(glm::mat4(1.0f), glm::vec3(-1, 1, 1));
    const glm::mat4 m = viewMatrix(mirrored);
    for (int i = 0; i < 4; ++i)
        for (int k = 0; k < 4; ++k) EXPECT_NEAR(a[i][k], m[i][k], 1e-5f);
}

TEST(Camera, LookAtAlongTheUpVectorIsStillAValidCamera) {
    const Camera down = lookAtCamera({0, 5, 0}, {0, 0, 0});
    const glm::mat4 v = viewMatrix(down);
    for (int i = 0; i < 4; ++i)
        for (int k = 0; k < 4; ++k) EXPECT_TRUE(std::isfinite(v[i][k]));
    expectNear(-glm::vec3(down.world[2]), {0, -1, 0});
    // As an orbit from +Z reaching the pole: -Z is up in the image, +X right.
    EXPECT_LT(projectToPixel(down, {0, 0, -1}, kW, kH).pixel.y, kH / 2.0f - 10);
    EXPECT_GT(projectToPixel(down, {1, 0, 0}, kW, kH).pixel.x, kW / 2.0f + 10);
    // Continuity with a camera just off the pole.
    const Camera near = orbitCamera({0, 0, 0}, 0, 0.01f, 5);
    expectNear(glm::vec3(near.world[1]), glm::vec3(down.world[1]), 1e-3f);
    const Camera up = lookAtCamera({0, -5, 0}, {0, 0, 0});
    expectNear(glm::vec3(up.world[1]), {0, 0, 1});
    // eye == target: looks down -Z rather than producing NaNs.
    const Camera same = lookAtCamera({1, 1, 1}, {1, 1, 1});
    expectNear(-glm::vec3(same.world[2]), {0, 0, -1});
}

TEST(Camera, FrameBoundsFitsTheBoundingSphere) {
    Bounds b;
    b.extend(glm::vec3(-1, 0, -2));
    b.extend(glm::vec3(3, 1, 0));
    for (float aspect : {16.0f / 9.0f, 1.0f, 0.5f}) {
        const uint32_t w = uint32_t(std::lround(720 * aspect)), h = 720;
        const Camera c = frameBounds(b, aspect);
        EXPECT_EQ(c.projection, Projection::Perspective);
        EXPECT_EQ(c.zfar, 0.0f);
        const glm::vec3 eye(c.world[3]);
        const float distance = glm::length(eye - b.center());
        EXPECT_GT(distance, b.radius());
        EXPECT_GT(c.znear, 0.0f);
        EXPECT_LT(c.znear, distance - b.radius());  // nothing of the model is clipped
        EXPECT_GT(eye.y, b.center().y);             // from a little above
        EXPECT_GT(eye.z, b.center().z);             // on the +Z side
        // Points all over the bounding sphere land in the image, and the sphere fills it within the margin.
        float maxX = 0, maxY = 0;
        for (int i = 0; i < 64; ++i)
            for (int k = 0; k < 32; ++k) {
                const float th = float(i) / 64 * 6.2831853f, ph = (float(k) + 0.5f) / 32 * 3.14159265f;
                const glm::vec3 p = b.center() + b.radius() * glm::vec3(std::sin(ph) * std::cos(th), std::cos(ph),
                                                                          std::sin(ph) * std::sin(th));
                const PixelPoint px = projectToPixel(c, p, w, h);
                ASSERT_TRUE(px.inFront);
                const float nx = std::abs(px.pixel.x / float(w) * 2 - 1), ny = std::abs(px.pixel.y / float(h) * 2 - 1);
                EXPECT_LE(nx, 1.0f);
                EXPECT_LE(ny, 1.0f);
                maxX = std::max(maxX, nx), maxY = std::max(maxY, ny);
            }
        EXPECT_GT(std::max(maxX, maxY), 0.85f) << aspect;  // tight in the limiting direction
    }
    // Empty bounds: a unit sphere at the origin.
    const Camera empty = frameBounds(Bounds{});
    EXPECT_NEAR(glm::length(glm::vec3(empty.world[3])), frameDistance(1.0f, glm::radians(45.0f), 16.0f / 9.0f), 1e-4f);
}

TEST(Camera, DefaultNear) {
    EXPECT_FLOAT_EQ(defaultNear(10, 2), 2.0f);           // a quarter of the gap
    EXPECT_NEAR(defaultNear(10, 9.999f), 0.00025f, 1e-6f);  // a quarter of a small gap too: nothing is nearer
    EXPECT_FLOAT_EQ(defaultNear(10, 10), 1e-5f);         // at least a millionth of the distance
    EXPECT_FLOAT_EQ(defaultNear(1, 2000), 2e-3f);        // inside: a millionth of the radius, so that a model
                                                         // 0.95 in front of the eye above a 2000 floor is drawn
    EXPECT_GT(defaultNear(0, 0), 0.0f);
}

// sameView is what the window asks of a reloaded scene file's camera: a glTF camera whose aspect ratio alone
// changed is a new view (the comparison had ignored it, so the reload kept the old framing), while the other
// projection's parameter (a perspective camera's ymag, kept for a switch to orthographic) is no change.
TEST(Camera, SameViewComparesWhatTheProjectionReads) {
    const Camera a = perspective(lookAtCamera({0, 0, 5}, {0, 0, 0}));
    EXPECT_TRUE(sameView(a, a));
    Camera b = a;
    b.aspectRatio = 2.0f;
    EXPECT_NE(projectionMatrix(a, 1.0f), projectionMatrix(b, 1.0f));
    EXPECT_FALSE(sameView(a, b));
    b = a;
    b.ymag = 7.0f;
    b.xmag = 3.0f;
    b.name = "other";
    EXPECT_EQ(projectionMatrix(a, 1.5f), projectionMatrix(b, 1.5f));
    EXPECT_TRUE(sameView(a, b));
    b = a;
    b.yfov *= 0.5f;
    EXPECT_FALSE(sameView(a, b));
    b = a;
    b.znear = 0.2f;
    EXPECT_FALSE(sameView(a, b));
    b = a;
    b.world = lookAtCamera({0, 1, 5}, {0, 0, 0}).world;
    EXPECT_FALSE(sameView(a, b));

    Camera o = a;
    o.projection = Projection::Orthographic;
    EXPECT_FALSE(sameView(a, o));
    Camera o2 = o;
    o2.yfov = 0.1f;  // not read by an orthographic projection
    EXPECT_TRUE(sameView(o, o2));
    o2.ymag = 2.0f;
    EXPECT_FALSE(sameView(o, o2));
}

}  // namespace
}  // namespace prism::scene
