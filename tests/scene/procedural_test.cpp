// Procedural shapes (normals, winding, tangent frames, uv orientation, bounds) and the studio environment.
#include <gtest/gtest.h>

#include <cmath>

#include "scene/procedural.h"

namespace prism::scene {
namespace {

// Every primitive of every instance, in world space: unit outward normals (outward = away from `centre` of
// each instance for closed shapes, or along `outward` when given), CCW triangles seen from outside, unit
// tangents perpendicular to the normal along +u with the bitangent cross(n, t) * w along -v (up in the image).
void checkSurface(const Model& m, bool closed, glm::vec3 outward = glm::vec3(0)) {
    ASSERT_FALSE(m.instances.empty());
    for (const Instance& inst : m.instances) {
        const glm::vec3 centre(inst.world[3]);
        for (const Primitive& p : m.meshes[inst.mesh].primitives) {
            ASSERT_TRUE(p.hasTangents);
            ASSERT_EQ(p.indices.size() % 3, 0u);
            ASSERT_GE(p.material, 0);
            ASSERT_LT(size_t(p.material), m.materials.size());
            for (const Vertex& v : p.vertices) {
                EXPECT_NEAR(glm::length(v.normal), 1.0f, 1e-5f);
                EXPECT_NEAR(glm::length(glm::vec3(v.tangent)), 1.0f, 1e-5f);
                EXPECT_NEAR(glm::dot(v.normal, glm::vec3(v.tangent)), 0.0f, 1e-5f);
                EXPECT_EQ(v.tangent.w, 1.0f);
                EXPECT_GE(v.uv0.x, 0.0f);
                EXPECT_LE(v.uv0.x, 1.0f);
                EXPECT_GE(v.uv0.y, 0.0f);
                EXPECT_LE(v.uv0.y, 1.0f);
                const glm::vec3 world = glm::vec3(inst.world * glm::vec4(v.position, 1));
                if (closed) EXPECT_GT(glm::dot(v.normal, world - centre), 0.0f);
                else EXPECT_GT(glm::dot(v.normal, outward), 0.99f);
                EXPECT_TRUE(p.bounds.min.x <= v.position.x && v.position.x <= p.bounds.max.x);
            }
            for (size_t t = 0; t < p.indices.size(); t += 3) {
                const Vertex& a = p.vertices[p.indices[t]];
                const Vertex& b = p.vertices[p.indices[t + 1]];
                const Vertex& c = p.vertices[p.indices[t + 2]];
                const glm::vec3 e1 = b.position - a.position, e2 = c.position - a.position;
                const glm::vec3 face = glm::cross(e1, e2);
                ASSERT_GT(glm::length(face), 0.0f) << "degenerate triangle " << t / 3;
                const glm::vec3 n = a.normal + b.normal + c.normal;
                EXPECT_GT(glm::dot(face, n), 0.0f) << "triangle " << t / 3 << " winds clockwise from outside";
                // dP/du and dP/dv of the triangle; the tangent frame must agree with them.
                const glm::vec2 d1 = b.uv0 - a.uv0, d2 = c.uv0 - a.uv0;
                const float det = d1.x * d2.y - d2.x * d1.y;
                if (std::abs(det) < 1e-12f) continue;
                const glm::vec3 dPdu = (e1 * d2.y - e2 * d1.y) / det;
                const glm::vec3 dPdv = (e2 * d1.x - e1 * d2.x) / det;
                const glm::vec3 t0(a.tangent);
                EXPECT_GT(glm::dot(t0, dPdu), 0.0f) << "tangent against +u, triangle " << t / 3;
                EXPECT_LT(glm::dot(glm::cross(a.normal, t0) * a.tangent.w, dPdv), 0.0f)
                    << "bitangent along +v, triangle " << t / 3;
            }
        }
    }
}

TEST(Procedural, Sphere) {
    const Model m = makeSphere(2.0f, 32);
    ASSERT_EQ(m.meshes.size(), 1u);
    ASSERT_EQ(m.instances.size(), 1u);
    checkSurface(m, true);
    const Primitive& p = m.meshes[0].primitives[0];
    for (const Vertex& v : p.vertices) {
        EXPECT_NEAR(glm::length(v.position), 2.0f, 1e-5f);
        EXPECT_NEAR(glm::length(v.normal - v.position / 2.0f), 0.0f, 1e-5f);
    }
    EXPECT_NEAR(p.bounds.min.y, -2.0f, 1e-5f);
    EXPECT_NEAR(p.bounds.max.y, 2.0f, 1e-5f);
    EXPECT_NEAR(p.bounds.min.x, -2.0f, 1e-3f);
    EXPECT_NEAR(p.bounds.max.z, 2.0f, 1e-3f);
    // 32 around, 16 rings: 2 x 32 x 16 minus the 2 x 32 degenerate pole triangles.
    EXPECT_EQ(p.indices.size() / 3, 2u * 32 * 16 - 2 * 32);
    // three.js mapping: u = 0.25 faces +Z, v = 0 is the north pole.
    int facingZ = 0;
    for (const Vertex& v : p.vertices) {
        if (std::abs(v.uv0.x - 0.25f) > 1e-6f || std::abs(v.uv0.y - 0.5f) > 1e-6f) continue;
        EXPECT_NEAR(glm::length(v.normal - glm::vec3(0, 0, 1)), 0.0f, 1e-5f);
        ++facingZ;
    }
    EXPECT_EQ(facingZ, 1);
    EXPECT_EQ(m.materials[0].metallicFactor, defaultShapeMaterial().metallicFactor);
    EXPECT_EQ(makeSphere(1.0f, 1).meshes[0].primitives[0].indices.size() / 3, 2u * 3 * 2 - 2 * 3);  // clamped to 3
    EXPECT_TRUE(p.lods.empty()) << "a sphere of given segments has no levels of detail";
}

TEST(Procedural, Cube) {
    Material gold;
    gold.name = "gold";
    const Model m = makeCube(3.0f, gold);
    checkSurface(m, true);
    const Primitive& p = m.meshes[0].primitives[0];
    EXPECT_EQ(p.vertices.size(), 24u);
    EXPECT_EQ(p.indices.size(), 36u);
    EXPECT_EQ(p.bounds.min, glm::vec3(-1.5f));
    EXPECT_EQ(p.bounds.max, glm::vec3(1.5f));
    EXPECT_EQ(m.materials[0].name, "gold");
    // Flat faces: every vertex of a face has the face's normal, which is an axis.
    for (const Vertex& v : p.vertices) EXPECT_NEAR(glm::dot(v.normal, v.position), 1.5f, 1e-5f);
}

TEST(Procedural, PlaneFacesUp) {
    const Model m = makePlane(4.0f);
    checkSurface(m, false, {0, 1, 0});
    const Primitive& p = m.meshes[0].primitives[0];
    EXPECT_EQ(p.bounds.min, glm::vec3(-2, 0, -2));
    EXPECT_EQ(p.bounds.max, glm::vec3(2, 0, 2));
    EXPECT_EQ(m.materials[0].name, "plane");
}

// Triangles of a model's primitives and of their levels of detail.
size_t everyTriangle(const Model& m) {
    size_t n = 0;
    for (const Instance& inst : m.instances)
        for (const Primitive& p : m.meshes[inst.mesh].primitives) {
            n += p.indices.size() / 3;
            for (const PrimitiveLod& l : p.lods) n += l.indices.size() / 3;
        }
    return n;
}

// The count the scene loader budgets with (before generating) is what the shapes make, levels of detail too.
TEST(Procedural, TriangleCountsAreWhatTheShapesMake) {
    for (uint32_t segments : {kAutoSegments, 1u, 2u, 3u, 4u, 5u, 16u, 63u, 64u, 1024u, 5000u}) {
        SCOPED_TRACE(segments);
        const Model sphere = makeSphere(1.0f, segments);
        EXPECT_EQ(sphereTriangleCount(segments), everyTriangle(sphere));
    }
    EXPECT_EQ(kCubeTriangles, makeCube().triangleCount());
    EXPECT_EQ(kPlaneTriangles, makePlane().triangleCount());
    for (uint32_t segments : {kAutoSegments, 16u})
        EXPECT_EQ(sphereGridTriangleCount(3, 5, segments),
                  everyTriangle(makeSphereGrid(3, 5, 1.0f, 0.25f, glm::vec4(1), segments)));
}

// A sphere without given segments carries coarser levels, each a whole sphere, whose errors are what their
// silhouettes stray: the most any edge's midpoint lies inside the sphere, which for a UV sphere is at the middle
// of a quad's diagonal at the equator: from (theta, phi) = (90 - d, 0) to (90, d) degrees, d = 360 / segments.
TEST(Procedural, AutomaticSpheresCarryLevelsOfDetail) {
    const float r = 2.0f;
    const Model m = makeSphere(r, kAutoSegments);
    const Primitive& p = m.meshes[0].primitives[0];
    EXPECT_EQ(p.indices.size() / 3, size_t(kSphereAutoFinest) * (kSphereAutoFinest - 2));
    // Then those kept for a moving view's frames.
    ASSERT_EQ(p.lods.size(), 5u);
    const uint32_t segments[] = {48, 32, 24, 16, 12};
    float previous = p.error;
    auto diagonalError = [r](uint32_t n) {
        const double d = 2 * 3.14159265358979323846 / n;
        // Unit ends (sin(90 - d), cos(90 - d), 0) and (cos d, 0, sin d): the cosine of the angle between them.
        const double c = std::cos(d) * std::cos(d);
        return float(r * (1 - std::sqrt((1 + c) / 2)));  // r (1 - cos(angle / 2))
    };
    EXPECT_NEAR(p.error, diagonalError(kSphereAutoFinest), 1e-5f);
    for (size_t i = 0; i < p.lods.size(); ++i) {
        SCOPED_TRACE(i);
        const PrimitiveLod& l = p.lods[i];
        EXPECT_EQ(l.indices.size() / 3, size_t(segments[i]) * (segments[i] - 2));
        for (const Vertex& v : l.vertices) EXPECT_NEAR(glm::length(v.position), r, 1e-5f);
        for (uint32_t idx : l.indices) ASSERT_LT(idx, l.vertices.size());
        EXPECT_GT(l.error, previous);
        EXPECT_NEAR(l.error, diagonalError(segments[i]), 1e-5f);
        EXPECT_EQ(l.moving, segments[i] < 24);
        previous = l.error;
    }
    EXPECT_EQ(sphereLevels(kAutoSegments, kGridAutoFinest), (std::vector<uint32_t>{48, 32, 24}));
    EXPECT_EQ(sphereLevels(16, kGridAutoFinest), (std::vector<uint32_t>{16}));
    EXPECT_EQ(sphereMovingLevels(kAutoSegments), (std::vector<uint32_t>{16, 12}));
    EXPECT_TRUE(sphereMovingLevels(16).empty()) << "a sphere of given segments has one level";
    EXPECT_TRUE(makeSphere(r, 16).meshes[0].primitives[0].lods.empty());
    for (const Mesh& mesh : makeSphereGrid(2, 2, 1.0f, 0.25f, glm::vec4(1), kAutoSegments).meshes)
        EXPECT_EQ(mesh.primitives[0].lods.size(), 4u);
}

TEST(Procedural, SphereGrid) {
    const Model m = makeSphereGrid(3, 5, 1.5f, 0.5f, {0.9f, 0.6f, 0.3f, 1.0f}, 16);
    ASSERT_EQ(m.instances.size(), 15u);
    ASSERT_EQ(m.meshes.size(), 15u);
    ASSERT_EQ(m.materials.size(), 15u);
    checkSurface(m, true);
    // Row r (top to bottom) metallic r/2, column c (left to right) roughness c/4.
    for (uint32_t r = 0; r < 3; ++r)
        for (uint32_t c = 0; c < 5; ++c) {
            const Instance& inst = m.instances[r * 5 + c];
            const Material& mat = m.materials[size_t(m.meshes[inst.mesh].primitives[0].material)];
            EXPECT_FLOAT_EQ(mat.metallicFactor, float(r) / 2);
            EXPECT_FLOAT_EQ(mat.roughnessFactor, float(c) / 4);
            EXPECT_EQ(mat.baseColorFactor, glm::vec4(0.9f, 0.6f, 0.3f, 1.0f));
            const glm::vec3 pos(inst.world[3]);
            EXPECT_FLOAT_EQ(pos.x, (float(c) - 2) * 1.5f);
            EXPECT_FLOAT_EQ(pos.y, (1 - float(r)) * 1.5f);
            EXPECT_EQ(pos.z, 0.0f);
        }
    EXPECT_EQ(m.materials[1].name, "m0.00 r0.25");
    EXPECT_EQ(m.materials[14].name, "m1.00 r1.00");
    EXPECT_EQ(m.instances[7].node, "sphere m0.50 r0.50");
    const Bounds b = m.bounds();
    EXPECT_NEAR(b.min.x, -3.5f, 1e-3f);
    EXPECT_NEAR(b.max.y, 2.0f, 1e-3f);
    // A single row or column: metallic / roughness 0, no division by zero.
    const Model one = makeSphereGrid(1, 1, 1, 0.5f, glm::vec4(1), 8);
    EXPECT_EQ(one.materials[0].name, "m0.00 r0.00");
}

// Equirect texel of a direction (README convention).
glm::vec3 lookup(const image::Image& img, glm::vec3 d) {
    const float u = 0.5f + std::atan2(d.z, d.x) / (2 * 3.14159265f), v = std::acos(d.y) / 3.14159265f;
    const auto x = std::min(uint32_t(u * float(img.width)), img.width - 1);
    const auto y = std::min(uint32_t(v * float(img.height)), img.height - 1);
    return {img.at(x, y, 0), img.at(x, y, 1), img.at(x, y, 2)};
}

TEST(Procedural, StudioEnvironment) {
    const image::Image a = studioEnvironment(256);
    ASSERT_EQ(a.width, 256u);
    ASSERT_EQ(a.height, 128u);
    ASSERT_EQ(a.channels, 3u);
    const image::Image b = studioEnvironment(256);
    EXPECT_EQ(a.pixels, b.pixels);  // deterministic, bit for bit
    for (float v : a.pixels) {
        ASSERT_TRUE(std::isfinite(v));
        ASSERT_GT(v, 0.0f);
        ASSERT_LE(v, kStudioMaxRadiance);
    }
    // Solid-angle weighted means: the upper hemisphere (walls, ceiling, the boxes) outshines the floor.
    double top = 0, bottom = 0;
    for (uint32_t y = 0; y < a.height; ++y) {
        const double w = std::sin((y + 0.5) / a.height * 3.14159265);
        for (uint32_t x = 0; x < a.width; ++x) {
            const double lum = 0.2126 * a.at(x, y, 0) + 0.7152 * a.at(x, y, 1) + 0.0722 * a.at(x, y, 2);
            (y < a.height / 2 ? top : bottom) += lum * w;
        }
    }
    EXPECT_GT(top, 3 * bottom);
    // The key light sits where studioKeyDirection says, much brighter than the walls; the floor is darker.
    const glm::vec3 key = lookup(a, studioKeyDirection());
    const glm::vec3 wall = lookup(a, glm::normalize(glm::vec3(-1, 0.1f, -1)));
    const glm::vec3 floorColour = lookup(a, {0, -1, 0});
    EXPECT_GT(key.g, 10 * wall.g);
    EXPECT_GT(wall.g, floorColour.g);
    // Grey walls: neutral.
    EXPECT_NEAR(wall.r, wall.b, 0.01f * wall.g);
    // The default size and the size rules.
    EXPECT_EQ(studioEnvironment().width, 512u);
    EXPECT_EQ(studioEnvironment(101).width, 100u);
}

}  // namespace
}  // namespace prism::scene
