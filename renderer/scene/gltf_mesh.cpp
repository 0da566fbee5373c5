#include "scene/gltf_mesh.h"

#include <cmath>
#include <cstring>
#include <numeric>
#include <optional>

#include "scene/gltf_accessors.h"
#include "scene/tangents.h"

namespace prism::scene::gltf {

namespace {

int attribute(const tinygltf::Primitive& p, const char* name) {
    auto it = p.attributes.find(name);
    return it == p.attributes.end() ? -1 : it->second;
}

// Strips and fans as triangle lists, with the vertex order the spec gives (glTF 2.0, "Primitive topology"):
// strip triangle i = {v_i, v_{i+1+i%2}, v_{i+2-i%2}}, fan triangle i = {v_{i+1}, v_{i+2}, v_0}.
std::vector<uint32_t> toTriangleList(const std::vector<uint32_t>& idx, int mode) {
    std::vector<uint32_t> out;
    if (idx.size() < 3) return out;
    out.reserve((idx.size() - 2) * 3);
    for (size_t i = 0; i + 2 < idx.size(); ++i) {
        if (mode == TINYGLTF_MODE_TRIANGLE_STRIP) {
            const size_t odd = i % 2;
            out.insert(out.end(), {idx[i], idx[i + 1 + odd], idx[i + 2 - odd]});
        } else {
            out.insert(out.end(), {idx[i + 1], idx[i + 2], idx[0]});
        }
    }
    return out;
}

// One vertex per triangle corner, each with its face's normal. Degenerate triangles get +Z (they cover no
// pixels; any unit normal keeps the shader finite).
void flatNormals(Primitive& prim) {
    std::vector<Vertex> out;
    out.reserve(prim.indices.size());
    for (size_t t = 0; t + 2 < prim.indices.size(); t += 3) {
        Vertex v[3] = {prim.vertices[prim.indices[t]], prim.vertices[prim.indices[t + 1]],
                       prim.vertices[prim.indices[t + 2]]};
        // robustNormalize: edges of 1e19 give a cross product whose squared length overflows float.
        glm::vec3 n = robustNormalize(glm::cross(v[1].position - v[0].position, v[2].position - v[0].position));
        if (n == glm::vec3(0)) n = glm::vec3(0, 0, 1);  // a degenerate triangle
        for (Vertex& x : v) {
            x.normal = n;
            out.push_back(x);
        }
    }
    prim.vertices = std::move(out);
    prim.indices.resize(prim.vertices.size());
    std::iota(prim.indices.begin(), prim.indices.end(), 0u);
}

// Vertices equal in every attribute become one (bitwise: 0 and -0 stay apart), with the triangles unchanged.
// For what the loader expanded itself (a non-indexed primitive, flat normals' vertex per corner): the triangles
// of a smooth or flat surface then share their vertices as an indexed mesh's do, which the visibility path's
// shade pass needs to shade the surface once across an edge rather than once per side (render/shade.glsl).
void weldIdenticalVertices(Primitive& prim) {
    static_assert(sizeof(Vertex) == 18 * sizeof(uint32_t), "Vertex has no padding: compared as its bytes");
    const size_t n = prim.vertices.size();
    auto hash = [](const Vertex& v) {
        uint32_t w[18];
        std::memcpy(w, &v, sizeof w);
        uint64_t h = 1469598103934665603ull;  // FNV-1a over the words
        for (uint32_t x : w) h = (h ^ x) * 1099511628211ull;
        return h ^ (h >> 29);
    };
    size_t slots = 16;
    while (slots < 2 * n) slots *= 2;
    std::vector<uint32_t> table(slots, UINT32_MAX);  // open addressing: the first vertex of each value
    std::vector<uint32_t> remap(n);
    std::vector<Vertex> kept;
    kept.reserve(n);
    for (size_t i = 0; i < n; ++i) {
        const Vertex& v = prim.vertices[i];
        size_t at = hash(v) & (slots - 1);
        while (table[at] != UINT32_MAX && std::memcmp(&kept[table[at]], &v, sizeof v) != 0) at = (at + 1) & (slots - 1);
        if (table[at] == UINT32_MAX) {
            table[at] = uint32_t(kept.size());
            kept.push_back(v);
        }
        remap[i] = table[at];
    }
    if (kept.size() == n) return;
    for (uint32_t& i : prim.indices) i = remap[i];
    prim.vertices = std::move(kept);
}

}  // namespace

Result<bool> buildPrimitive(const tinygltf::Model& model, const tinygltf::Primitive& primitive,
                            const TextureRef* tangentSource, Primitive& out, MeshNotes& notes) {
    const int mode = primitive.mode < 0 ? TINYGLTF_MODE_TRIANGLES : primitive.mode;
    if (mode >= TINYGLTF_MODE_POINTS && mode <= TINYGLTF_MODE_LINE_STRIP) {
        ++notes.skippedNonTriangles;
        return false;
    }
    if (mode != TINYGLTF_MODE_TRIANGLES && mode != TINYGLTF_MODE_TRIANGLE_STRIP &&
        mode != TINYGLTF_MODE_TRIANGLE_FAN)
        return fail("invalid mode %d", mode);
    const int posIndex = attribute(primitive, "POSITION");
    if (posIndex < 0) {
        ++notes.skippedNoPosition;
        return false;
    }

    auto positions = readFloats(model, posIndex, {3});
    if (!positions) return fail("POSITION: %s", positions.error().c_str());
    const size_t n = positions->count;
    if (n == 0) return false;  // nothing to draw (an empty accessor is valid JSON, if pointless)
    out.vertices.assign(n, Vertex{});
    for (size_t i = 0; i < n; ++i) {
        glm::vec3 p(positions->values[3 * i], positions->values[3 * i + 1], positions->values[3 * i + 2]);
        for (int c = 0; c < 3; ++c)
            if (!std::isfinite(p[c])) {
                p[c] = 0;
                ++notes.nonFinitePositions;
            }
        out.vertices[i].position = p;
    }

    // Optional attributes, each with POSITION's count.
    auto optional = [&](const char* name, std::initializer_list<uint32_t> allowed,
                        bool forceNormalized = false) -> Result<std::optional<FloatArray>> {
        const int index = attribute(primitive, name);
        if (index < 0) return std::optional<FloatArray>{};
        auto values = readFloats(model, index, allowed, forceNormalized);
        if (!values) return fail("%s: %s", name, values.error().c_str());
        if (values->count != n)
            return fail("%s: accessor %d has %zu elements, POSITION has %zu", name, index, values->count, n);
        return std::optional<FloatArray>(std::move(*values));
    };
    auto normals = optional("NORMAL", {3});
    if (!normals) return std::move(normals).takeError();
    auto tangents = optional("TANGENT", {4});
    if (!tangents) return std::move(tangents).takeError();
    auto uv0 = optional("TEXCOORD_0", {2});
    if (!uv0) return std::move(uv0).takeError();
    auto uv1 = optional("TEXCOORD_1", {2});
    if (!uv1) return std::move(uv1).takeError();
    auto colors = optional("COLOR_0", {3, 4}, /*forceNormalized*/ true);
    if (!colors) return std::move(colors).takeError();

    for (size_t i = 0; i < n; ++i) {
        Vertex& v = out.vertices[i];
        if (*normals) {
            const float* s = &(*normals)->values[3 * i];
            // The spec requires unit normals; renormalise any other length (robustly: 1e20 and 1e-30 had
            // overflowed and underflowed to the fallback), keep +Z for zero vectors.
            const glm::vec3 nrm = robustNormalize(glm::vec3(s[0], s[1], s[2]));
            v.normal = nrm != glm::vec3(0) ? nrm : glm::vec3(0, 0, 1);
        }
        if (*tangents) {
            const float* s = &(*tangents)->values[4 * i];
            const glm::vec3 t = robustNormalize(glm::vec3(s[0], s[1], s[2]));
            v.tangent = glm::vec4(t != glm::vec3(0) ? t : anyPerpendicular(v.normal), s[3] < 0 ? -1.0f : 1.0f);
        }
        if (*uv0) v.uv0 = glm::vec2((*uv0)->values[2 * i], (*uv0)->values[2 * i + 1]);
        if (*uv1) v.uv1 = glm::vec2((*uv1)->values[2 * i], (*uv1)->values[2 * i + 1]);
        if (*colors) {
            const uint32_t c = (*colors)->components;
            const float* s = &(*colors)->values[c * i];
            v.color = glm::vec4(s[0], s[1], s[2], c == 4 ? s[3] : 1.0f);
        }
    }

    std::vector<uint32_t> indices;
    if (primitive.indices >= 0) {
        auto read = readIndices(model, primitive.indices);
        if (!read) return fail("indices: %s", read.error().c_str());
        indices = std::move(*read);
        for (uint32_t i : indices)
            if (i >= n)
                return fail("indices: accessor %d has index %u >= vertex count %zu", primitive.indices, i, n);
    } else {
        indices.resize(n);
        std::iota(indices.begin(), indices.end(), 0u);
    }
    if (mode == TINYGLTF_MODE_TRIANGLES) {
        if (indices.size() % 3)
            return fail("%zu %s is not a multiple of 3 (mode TRIANGLES)", indices.size(),
                        primitive.indices >= 0 ? "indices" : "vertices");
        out.indices = std::move(indices);
    } else {
        out.indices = toTriangleList(indices, mode);
    }

    if (!*normals) {
        flatNormals(out);
        out.hasTangents = false;  // given tangents are ignored without normals (spec)
    } else {
        out.hasTangents = bool(*tangents);
    }
    if (!out.hasTangents && tangentSource) {
        const uint32_t set = tangentSource->texCoord;
        if ((set == 0 && *uv0) || (set == 1 && *uv1)) {
            generateTangents(out.vertices, out.indices, set, tangentSource->transform);
            out.hasTangents = true;
        } else {
            ++notes.tangentsWithoutUvs;
        }
    }
    if (primitive.indices < 0 || !*normals) weldIdenticalVertices(out);
    for (const Vertex& v : out.vertices) out.bounds.extend(v.position);
    return true;
}

}  // namespace prism::scene::gltf
