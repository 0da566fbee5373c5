// One glTF mesh primitive into a scene::Primitive: attributes into interleaved Vertex records, indices (or
// 0..n-1), strips and fans into triangle lists, flat normals where NORMAL is absent (vertices unwelded, as the
// spec requires; given tangents are then ignored, as it also requires), generated tangents where asked.
#pragma once
#include <cstddef>

#include "core/result.h"
#include "scene/gltf_tinygltf.h"
#include "scene/model.h"

namespace prism::scene::gltf {

// What was left out, counted over a file so that each kind is one warning.
struct MeshNotes {
    size_t skippedNonTriangles = 0;  // POINTS, LINES, LINE_LOOP, LINE_STRIP
    size_t skippedNoPosition = 0;    // no POSITION: the spec says skip
    size_t nonFinitePositions = 0;   // NaN/Inf position components, set to 0
    size_t tangentsWithoutUvs = 0;   // a normal texture whose TEXCOORD set the primitive lacks
};

// Builds `out` from `primitive`. tangentSource: the normal texture whose coordinates (its TEXCOORD set through
// its KHR_texture_transform) tangents are generated from when the primitive has no TANGENT, or nullptr for
// none. Returns false (no error) when the primitive is skipped; errors name the attribute and accessor
// ("NORMAL: accessor 4: ...").
Result<bool> buildPrimitive(const tinygltf::Model& model, const tinygltf::Primitive& primitive,
                            const TextureRef* tangentSource, Primitive& out, MeshNotes& notes);

}  // namespace prism::scene::gltf
