// Procedural content that needs no files: shapes as Models (one mesh, one material, one instance at the origin,
// except the sphere grid) and the built-in studio environment. The bundled default scene and the tests use them
// so that everything runs on a fresh machine.
//
// Geometry follows glTF: triangles wind counter-clockwise seen from outside, normals are unit and point outward,
// tangents are unit, perpendicular to the normal, along +u, with w = +1 (bitangent = cross(normal, tangent)
// points along -v, i.e. up in the texture image), uv (0, 0) is the top-left of the image.
#pragma once
#include <cstddef>
#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

#include "image/image.h"
#include "scene/model.h"

namespace prism::scene {

// The material shapes get when none is given: a neutral grey dielectric of medium roughness (glTF's default,
// metallic 1 and roughness 1, looks like dull lead on a shape).
Material defaultShapeMaterial();

// `segments` of a sphere that tessellates itself to its size on screen: the sphere carries levels of detail
// (Primitive::lods) from the finest (kSphereAutoFinest, or kGridAutoFinest in a grid) down to 24 segments, and
// the renderer draws, each frame, the coarsest whose silhouette strays less than config::kLodPixelError; below
// those, the levels of sphereMovingLevels, which only the frames of a moving view draw.
inline constexpr uint32_t kAutoSegments = 0;
inline constexpr uint32_t kSphereAutoFinest = 64, kGridAutoFinest = 48;

// UV sphere about the origin: `segments` around the equator (clamped to 3..1024), half as many (at least 2)
// from pole to pole, or kAutoSegments. Texture mapping as three.js's SphereGeometry: u = 0 at -X, u = 0.25 at
// +Z, u = 0.5 at +X, increasing eastward seen from outside; v = 0 at the north pole (+Y).
Model makeSphere(float radius = 0.5f, uint32_t segments = 64, const Material& material = defaultShapeMaterial());

// The segments of each level a sphere of `segments` has, finest first: `segments` alone (clamped as makeSphere
// clamps them), or for kAutoSegments `finest` and the coarser levels.
std::vector<uint32_t> sphereLevels(uint32_t segments, uint32_t finest);

// The segments of the levels below sphereLevels' that only a moving view's frames draw (PrimitiveLod::moving),
// finest first: none unless `segments` is kAutoSegments.
std::vector<uint32_t> sphereMovingLevels(uint32_t segments);

// The triangles the shapes make, every level counted, for a budget checked before anything is generated (the
// scene loader's, config::kMaxProceduralTriangles).
size_t sphereTriangleCount(uint32_t segments, uint32_t finest = kSphereAutoFinest);
size_t sphereGridTriangleCount(uint32_t rows, uint32_t columns, uint32_t segments);
inline constexpr size_t kCubeTriangles = 12, kPlaneTriangles = 2;

// Axis-aligned cube of edge `size` centred on the origin; 4 vertices per face, each face's uv covering 0..1
// with the image upright seen from outside (on the top face, up in the image is -Z; on the bottom, +Z).
Model makeCube(float size = 1.0f, const Material& material = defaultShapeMaterial());

// Square of edge `size` in the y = 0 plane facing +Y, centred on the origin; uv 0..1 with +X to the right and
// -Z up in the image.
Model makePlane(float size = 10.0f, const Material& material = defaultShapeMaterial());

// rows x columns spheres in the z = 0 plane facing +Z, centred on the origin, `spacing` between centres. Row r
// (top to bottom) has metallic r / (rows - 1), column c (left to right, +X) roughness c / (columns - 1) (0 for
// a single row or column). Each sphere is its own mesh with its own material named "m0.25 r0.50" (metallic,
// roughness), instanced once: a Primitive carries its material, so spheres cannot share one mesh. `segments`
// as makeSphere's (kAutoSegments: up to kGridAutoFinest).
Model makeSphereGrid(uint32_t rows, uint32_t columns, float spacing, float radius, glm::vec4 baseColor,
                     uint32_t segments = 48);

// The built-in environment: a soft photo studio as an equirect HDR, width x width / 2 (width clamped to
// 16..8192, even), RGB float, README's convention (u = 0.5 + atan2(d.z, d.x) / 2pi, v = acos(d.y) / pi, row 0
// at +Y). Neutral grey walls, a brighter ceiling, a darker floor, a large soft key box above-left of the +Z
// side (where framed cameras stand), a dimmer fill box on the right and a narrow rim strip behind. Every value
// is positive and at most kStudioMaxRadiance (no fireflies); deterministic (no random numbers).
image::Image studioEnvironment(uint32_t width = 512);
inline constexpr float kStudioMaxRadiance = 50.0f;

// Direction (unit, from the origin) to the centre of the studio's key light: scene lights that should agree
// with the environment's shading use its negation as their direction.
glm::vec3 studioKeyDirection();

}  // namespace prism::scene
