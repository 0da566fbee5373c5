// Per-vertex tangents for an indexed triangle list, from its texture coordinates. MikkTSpace (the reference the
// glTF spec names) is not packaged for Debian, so this is a small generator following the same ideas (Lengyel
// 2001, Mikkelsen 2008):
//   1. per triangle, the tangent T = dP/du and bitangent B = dP/dv from the UV derivatives of its edges;
//      triangles whose UVs are degenerate (zero UV area) contribute nothing;
//   2. per corner, T is projected into the vertex normal's plane, normalised, and accumulated with the corner
//      angle as its weight (so a vertex's result does not depend on how its fan is triangulated);
//   3. the handedness sign w = sign(dot(cross(N, T), -B)) is taken per corner: glTF's bitangent cross(N, T) * w
//      is the normal map's +Y, up the image, while v grows down it (checked against the MikkTSpace tangents
//      that NormalTangentMirrorTest ships: cross(N, T) * w = -dP/dv on every triangle, mirrored ones included);
//      a vertex whose corners disagree
//      (a mirrored-UV seam that shares vertices) is split, one copy per sign, so each vertex has one
//      consistent sign and its tangent averages only the corners of that sign;
//   4. the sum is Gram-Schmidt orthogonalised against N; a vertex with no usable contribution gets a fallback
//      frame: any unit vector perpendicular to N, w = +1.
// It is not bit-identical to MikkTSpace (which also splits by tangent-space angle and averages over smoothing
// groups), but it agrees on meshes with smooth UVs, which is what baked normal maps expect in practice.
#pragma once
#include <cstdint>
#include <vector>

#include "scene/model.h"

namespace prism::scene {

// Fills Vertex::tangent from uv0 (uvSet 0) or uv1 (uvSet 1) and the normals. The uvs are read through
// `transform`, the normal texture's KHR_texture_transform: the glTF spec generates tangents from the normal
// texture's coordinates, so T follows the transformed u and w the transformed uvs' handedness (a rotated map
// turns T, a mirroring scale flips w), as the shader's frame from uv derivatives has them. May append vertices
// (sign splits) and rewrite `indices` to use them. indices.size() must be a multiple of 3 and every index in
// range.
void generateTangents(std::vector<Vertex>& vertices, std::vector<uint32_t>& indices, uint32_t uvSet,
                      const TextureTransform& transform = {});

// A unit vector perpendicular to the unit vector n (the fallback tangent).
glm::vec3 anyPerpendicular(const glm::vec3& n);

}  // namespace prism::scene
