#include "scene/tangents.h"

#include <algorithm>
#include <cmath>

namespace prism::scene {

glm::vec3 anyPerpendicular(const glm::vec3& n) {
    // Project the axis least aligned with n into n's plane; for n = +Z this gives +X (Vertex's default tangent).
    const glm::vec3 axis = std::abs(n.x) < 0.9f ? glm::vec3(1, 0, 0) : glm::vec3(0, 1, 0);
    const glm::vec3 t = axis - n * glm::dot(n, axis);
    const float len = glm::length(t);
    return len > 1e-6f ? t / len : glm::vec3(1, 0, 0);
}

void generateTangents(std::vector<Vertex>& vertices, std::vector<uint32_t>& indices, uint32_t uvSet,
                      const TextureTransform& transform) {
    const size_t n = vertices.size();
    // Accumulated tangent per (vertex, sign): slot 2v for w = +1, 2v + 1 for w = -1.
    std::vector<glm::vec3> sum(2 * n, glm::vec3(0));
    std::vector<uint8_t> signs(n, 0);                    // bit 0: a +1 corner, bit 1: a -1 corner
    std::vector<int8_t> cornerSign(indices.size(), 0);  // 0: the corner contributed nothing
    // Only differences of uvs are used, so the transform's offset drops out.
    const glm::mat2 linear = transform.linear();
    auto uv = [uvSet, &linear](const Vertex& v) { return linear * (uvSet ? v.uv1 : v.uv0); };

    for (size_t t = 0; t + 2 < indices.size(); t += 3) {
        const uint32_t idx[3] = {indices[t], indices[t + 1], indices[t + 2]};
        const glm::vec3 p[3] = {vertices[idx[0]].position, vertices[idx[1]].position, vertices[idx[2]].position};
        const glm::vec2 w[3] = {uv(vertices[idx[0]]), uv(vertices[idx[1]]), uv(vertices[idx[2]])};
        const glm::vec3 e1 = p[1] - p[0], e2 = p[2] - p[0];
        const glm::vec2 d1 = w[1] - w[0], d2 = w[2] - w[0];
        const float det = d1.x * d2.y - d2.x * d1.y;
        // Zero UV area: no defined dP/du. The negated test also rejects NaN.
        if (!(std::abs(det) > 1e-20f)) continue;
        // Solve [e1 e2] = [T B] [d1 d2] for T = dP/du and B = dP/dv.
        const glm::vec3 T = (e1 * d2.y - e2 * d1.y) / det;
        const glm::vec3 B = (e2 * d1.x - e1 * d2.x) / det;
        for (int k = 0; k < 3; ++k) {
            const glm::vec3& N = vertices[idx[k]].normal;
            const glm::vec3 a = p[(k + 1) % 3] - p[k], b = p[(k + 2) % 3] - p[k];
            const float la = glm::length(a), lb = glm::length(b);
            if (!(la > 0 && lb > 0)) continue;
            const float angle = std::acos(std::clamp(glm::dot(a, b) / (la * lb), -1.0f, 1.0f));
            glm::vec3 tp = T - N * glm::dot(N, T);  // into the vertex's tangent plane
            const float len = glm::length(tp);
            if (!(len > 1e-20f)) continue;
            tp /= len;
            // glTF's bitangent cross(N, T) * w points up the image (the normal map's +Y), which is -dP/dv
            // because v grows down the image: w = +1 where cross(N, T) and dP/dv disagree.
            const bool negative = glm::dot(glm::cross(N, T), B) > 0;
            sum[2 * idx[k] + (negative ? 1 : 0)] += tp * angle;
            signs[idx[k]] |= negative ? 2 : 1;
            cornerSign[t + size_t(k)] = negative ? -1 : 1;
        }
    }

    // Split vertices used with both signs: the original keeps +1, a copy appended at the end takes -1.
    std::vector<uint32_t> negativeCopy(n, UINT32_MAX);
    for (size_t v = 0; v < n; ++v)
        if (signs[v] == 3) {
            negativeCopy[v] = uint32_t(vertices.size());
            vertices.push_back(vertices[v]);
        }
    for (size_t c = 0; c < indices.size(); ++c)
        if (cornerSign[c] < 0 && negativeCopy[indices[c]] != UINT32_MAX) indices[c] = negativeCopy[indices[c]];

    auto finish = [](Vertex& vertex, glm::vec3 s, float sign) {
        const glm::vec3& N = vertex.normal;
        s -= N * glm::dot(N, s);  // Gram-Schmidt against the normal
        const float len = glm::length(s);
        if (len > 1e-12f) {
            vertex.tangent = glm::vec4(s / len, sign);
        } else {
            const float nl = glm::length(N);
            vertex.tangent = glm::vec4(anyPerpendicular(nl > 0 ? N / nl : glm::vec3(0, 0, 1)), sign);
        }
    };
    for (size_t v = 0; v < n; ++v) {
        const bool negativeOnly = signs[v] == 2;
        finish(vertices[v], sum[2 * v + (negativeOnly ? 1 : 0)], negativeOnly ? -1.0f : 1.0f);
        if (negativeCopy[v] != UINT32_MAX) finish(vertices[negativeCopy[v]], sum[2 * v + 1], -1.0f);
    }
}

}  // namespace prism::scene
