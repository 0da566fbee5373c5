#include "scene/procedural.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace prism::scene {

namespace {

constexpr float kPi = 3.14159265358979f;

Primitive finish(std::vector<Vertex> vertices, std::vector<uint32_t> indices, int32_t material) {
    Primitive p;
    for (const Vertex& v : vertices) p.bounds.extend(v.position);
    p.vertices = std::move(vertices);
    p.indices = std::move(indices);
    p.material = material;
    p.hasTangents = true;
    return p;
}

// A model of one mesh holding `primitive`, instanced once at the origin.
Model single(const char* name, Primitive primitive, const Material& material) {
    Model m;
    m.materials.push_back(material);
    if (m.materials.back().name.empty()) m.materials.back().name = name;
    primitive.material = 0;
    m.meshes.push_back(Mesh{name, {std::move(primitive)}});
    m.instances.push_back(Instance{0, glm::mat4(1.0f), name});
    return m;
}

// Segments around the equator and rings from pole to pole of a sphere of `segments`.
uint32_t sphereAround(uint32_t segments) { return std::clamp(segments, 3u, 1024u); }
uint32_t sphereRings(uint32_t around) { return std::max(around / 2, 2u); }

// The surface of a UV sphere of `around` segments.
PrimitiveLod sphereSurface(float radius, uint32_t around) {
    const uint32_t rings = sphereRings(around);
    PrimitiveLod out;
    std::vector<Vertex>& vertices = out.vertices;
    vertices.reserve(size_t(rings + 1) * (around + 1));
    for (uint32_t i = 0; i <= rings; ++i) {
        const float v = float(i) / float(rings);
        const float theta = v * kPi;  // from +Y
        for (uint32_t j = 0; j <= around; ++j) {
            // The poles are one point each: centring their u between the columns keeps the texture symmetric
            // (the last column's pole vertex is unused, as no triangle needs it).
            const bool pole = (i == 0 || i == rings) && j < around;
            const float u = (float(j) + (pole ? 0.5f : 0.0f)) / float(around);
            const float phi = u * 2 * kPi;
            Vertex vert;
            // three.js's parametrisation: u = 0 at -X, 0.25 at +Z; u grows eastward seen from outside.
            const glm::vec3 n(-std::sin(theta) * std::cos(phi), std::cos(theta), std::sin(theta) * std::sin(phi));
            vert.normal = glm::normalize(n);
            vert.position = radius * vert.normal;
            // d(position)/du, normalised; independent of theta, so defined at the poles as well.
            vert.tangent = glm::vec4(std::sin(phi), 0, std::cos(phi), 1);
            vert.uv0 = vert.uv1 = {u, v};
            vertices.push_back(vert);
        }
    }
    std::vector<uint32_t>& indices = out.indices;
    auto at = [&](uint32_t i, uint32_t j) { return i * (around + 1) + j; };
    for (uint32_t i = 0; i < rings; ++i)
        for (uint32_t j = 0; j < around; ++j) {
            // a (top left) b (bottom left) c (bottom right) d (top right) seen from outside: CCW is a b c, a c d.
            const uint32_t a = at(i, j), b = at(i + 1, j), c = at(i + 1, j + 1), d = at(i, j + 1);
            // The first ring has a == d at the north pole, the last b == c at the south pole: one triangle each.
            if (i + 1 != rings) indices.insert(indices.end(), {a, b, c});
            if (i != 0) indices.insert(indices.end(), {a, c, d});
        }
    // A silhouette runs along edges, and strays most at the middle of the longest: a quad's diagonal at the
    // equator, nearly twice a ring edge's r (1 - cos(pi / around)). Measured rather than derived.
    for (size_t t = 0; t + 2 < indices.size(); t += 3)
        for (size_t e = 0; e < 3; ++e) {
            const glm::vec3 mid = (vertices[indices[t + e]].position + vertices[indices[t + (e + 1) % 3]].position) * 0.5f;
            out.error = std::max(out.error, radius - glm::length(mid));
        }
    return out;
}

// A sphere with its levels (sphereLevels) as the primitive and its lods.
Primitive spherePrimitive(float radius, uint32_t segments, uint32_t finest) {
    const std::vector<uint32_t> levels = sphereLevels(segments, finest);
    PrimitiveLod top = sphereSurface(radius, levels[0]);
    Primitive p;
    for (const Vertex& v : top.vertices) p.bounds.extend(v.position);
    p.vertices = std::move(top.vertices);
    p.indices = std::move(top.indices);
    p.error = top.error;
    p.material = 0;
    p.hasTangents = true;
    for (size_t i = 1; i < levels.size(); ++i) p.lods.push_back(sphereSurface(radius, levels[i]));
    for (uint32_t s : sphereMovingLevels(segments)) {
        p.lods.push_back(sphereSurface(radius, s));
        p.lods.back().moving = true;
    }
    return p;
}

}  // namespace

std::vector<uint32_t> sphereLevels(uint32_t segments, uint32_t finest) {
    if (segments != kAutoSegments) return {sphereAround(segments)};
    // About 2/3 from one level to the next: a level is chosen when its error is under config::kLodPixelError,
    // so the one drawn errs by 0.44 to 1 times that (the error goes as 1 / segments^2). None below 24: a small
    // sphere's picture then drifts from the fine one's by more than the golden tests allow, its silhouette
    // within the error but edge pixels a large part of it (12 pixels of radius at 16 segments: 35.6 dB
    // against 48 segments' picture; 24: 41.2 dB).
    std::vector<uint32_t> out{sphereAround(finest)};
    for (uint32_t s : {64u, 48u, 32u, 24u})
        if (s < out.front()) out.push_back(s);
    return out;
}

std::vector<uint32_t> sphereMovingLevels(uint32_t segments) {
    // While the view moves the window renders smaller frames, scaled up, and a picture only lasts a frame: the
    // default scene's 25 spheres at 24 segments (13k triangles) took ~14 ms of a 640x360 frame on lavapipe, whose
    // rasterizer pays per triangle; at 16 segments they are 5.6k. No still picture draws these (the golden
    // tests' small spheres drift too far from the fine ones'; see sphereLevels).
    if (segments != kAutoSegments) return {};
    return {16u, 12u};
}

// Two triangles per quad, one at each pole: around x (2 rings - 2), for each level.
size_t sphereTriangleCount(uint32_t segments, uint32_t finest) {
    size_t n = 0;
    std::vector<uint32_t> levels = sphereLevels(segments, finest);
    for (uint32_t s : sphereMovingLevels(segments)) levels.push_back(s);
    for (uint32_t around : levels) n += size_t(around) * (2 * size_t(sphereRings(around)) - 2);
    return n;
}

size_t sphereGridTriangleCount(uint32_t rows, uint32_t columns, uint32_t segments) {
    return size_t(rows) * columns * sphereTriangleCount(segments, kGridAutoFinest);
}

namespace {

// One quad facing `normal`, with `right` and `up` as seen from outside (cross(right, up) == normal), each of
// half length `half`, centred at normal * offset.
void addQuad(std::vector<Vertex>& vertices, std::vector<uint32_t>& indices, glm::vec3 normal, glm::vec3 right,
             glm::vec3 up, float half, float offset) {
    const auto base = uint32_t(vertices.size());
    const glm::vec2 corners[4] = {{-1, -1}, {1, -1}, {1, 1}, {-1, 1}};  // BL BR TR TL
    for (const glm::vec2& c : corners) {
        Vertex v;
        v.position = normal * offset + (right * c.x + up * c.y) * half;
        v.normal = normal;
        v.tangent = glm::vec4(right, 1);
        v.uv0 = v.uv1 = {(c.x + 1) * 0.5f, (1 - c.y) * 0.5f};  // image row 0 at the top (+up)
        vertices.push_back(v);
    }
    indices.insert(indices.end(), {base, base + 1, base + 2, base, base + 2, base + 3});
}

// --- Studio environment ---

float smoothstep(float e0, float e1, float x) {
    const float t = std::clamp((x - e0) / (e1 - e0), 0.0f, 1.0f);
    return t * t * (3 - 2 * t);
}

// A rectangular soft box with rounded corners, seen from the origin: its centre direction, half extents in its
// tangent plane (tan of the half angles), radiance (RGB).
struct SoftBox {
    glm::vec3 axis;
    glm::vec2 half;
    glm::vec3 radiance;
};

const glm::vec3 kKeyAxis = glm::normalize(glm::vec3(-0.55f, 0.6f, 0.6f));

// Values: the walls reflect a little under 1/2 of what reaches them and the boxes are 20-40x the walls, about
// the ratio of a lit studio; the key gives about twice the irradiance of the rest together, so that a default
// exposure of 0 renders a white diffuse surface facing it near 0.8 after tone mapping.
const SoftBox kBoxes[] = {
    {kKeyAxis, {0.30f, 0.20f}, {9.0f, 8.8f, 8.4f}},                                            // key, warm white
    {glm::normalize(glm::vec3(0.85f, 0.35f, 0.45f)), {0.35f, 0.20f}, {2.3f, 2.4f, 2.6f}},      // fill, cooler
    {glm::normalize(glm::vec3(0.0f, 0.45f, -0.9f)), {0.60f, 0.05f}, {6.0f, 6.0f, 6.0f}},       // rim strip
};

float boxWeight(const SoftBox& box, glm::vec3 d) {
    const float c = glm::dot(d, box.axis);
    if (c <= 0.05f) return 0.0f;
    const glm::vec3 right = glm::normalize(glm::cross(box.axis, glm::vec3(0, 1, 0)));
    const glm::vec3 up = glm::cross(right, box.axis);
    const glm::vec3 p = d / c - box.axis;  // on the tangent plane at distance 1
    const glm::vec2 q(glm::dot(p, right), glm::dot(p, up));
    // Rounded-rectangle signed distance (negative inside), corner radius 0.04.
    constexpr float corner = 0.04f, soft = 0.03f;
    const glm::vec2 e = glm::abs(q) - (box.half - corner);
    const float sdf = glm::length(glm::max(e, glm::vec2(0))) + std::min(std::max(e.x, e.y), 0.0f) - corner;
    // A soft edge plus a faint glow around the box (diffusion fabric spills a little light).
    const float inside = 1.0f - smoothstep(-soft, soft, sdf);
    const float glow = sdf > 0 ? 0.04f * std::exp(-sdf / 0.12f) : 0.04f;
    return inside + glow;
}

glm::vec3 studioRadiance(glm::vec3 d) {
    // Room: darker floor, grey walls brightening towards the ceiling, blended across the horizon over about
    // 14 degrees, as a studio's curved cove (a sharp horizon line would show in every reflection).
    const float wall = 0.28f + 0.22f * std::max(d.y, 0.0f) * std::max(d.y, 0.0f);
    const float floorValue = 0.09f + 0.03f * std::max(-d.y, 0.0f);
    glm::vec3 l(floorValue + (wall - floorValue) * smoothstep(-0.12f, 0.12f, d.y));
    for (const SoftBox& box : kBoxes) l += box.radiance * boxWeight(box, d);
    return glm::min(l, glm::vec3(kStudioMaxRadiance));
}

}  // namespace

Material defaultShapeMaterial() {
    Material m;
    m.baseColorFactor = {0.8f, 0.8f, 0.8f, 1.0f};
    m.metallicFactor = 0;
    m.roughnessFactor = 0.5f;
    return m;
}

Model makeSphere(float radius, uint32_t segments, const Material& material) {
    return single("sphere", spherePrimitive(radius, segments, kSphereAutoFinest), material);
}

Model makeCube(float size, const Material& material) {
    std::vector<Vertex> vertices;
    std::vector<uint32_t> indices;
    const float h = size * 0.5f;
    const glm::vec3 X(1, 0, 0), Y(0, 1, 0), Z(0, 0, 1);
    addQuad(vertices, indices, Z, X, Y, h, h);
    addQuad(vertices, indices, -Z, -X, Y, h, h);
    addQuad(vertices, indices, X, -Z, Y, h, h);
    addQuad(vertices, indices, -X, Z, Y, h, h);
    addQuad(vertices, indices, Y, X, -Z, h, h);
    addQuad(vertices, indices, -Y, X, Z, h, h);
    return single("cube", finish(std::move(vertices), std::move(indices), 0), material);
}

Model makePlane(float size, const Material& material) {
    std::vector<Vertex> vertices;
    std::vector<uint32_t> indices;
    addQuad(vertices, indices, {0, 1, 0}, {1, 0, 0}, {0, 0, -1}, size * 0.5f, 0.0f);
    return single("plane", finish(std::move(vertices), std::move(indices), 0), material);
}

Model makeSphereGrid(uint32_t rows, uint32_t columns, float spacing, float radius, glm::vec4 baseColor,
                     uint32_t segments) {
    Model m;
    const Primitive sphere = spherePrimitive(radius, segments, kGridAutoFinest);
    for (uint32_t r = 0; r < rows; ++r)
        for (uint32_t c = 0; c < columns; ++c) {
            Material mat;
            mat.baseColorFactor = baseColor;
            mat.metallicFactor = rows > 1 ? float(r) / float(rows - 1) : 0.0f;
            mat.roughnessFactor = columns > 1 ? float(c) / float(columns - 1) : 0.0f;
            char name[32];
            std::snprintf(name, sizeof name, "m%.2f r%.2f", double(mat.metallicFactor), double(mat.roughnessFactor));
            mat.name = name;
            Primitive p = sphere;
            p.material = int32_t(m.materials.size());
            m.materials.push_back(std::move(mat));
            const auto mesh = uint32_t(m.meshes.size());
            m.meshes.push_back(Mesh{std::string("sphere ") + name, {std::move(p)}});
            const glm::vec3 centre((float(c) - float(columns - 1) * 0.5f) * spacing,
                                   (float(rows - 1) * 0.5f - float(r)) * spacing, 0.0f);
            glm::mat4 world(1.0f);
            world[3] = glm::vec4(centre, 1);
            m.instances.push_back(Instance{mesh, world, std::string("sphere ") + name});
        }
    return m;
}

glm::vec3 studioKeyDirection() { return kKeyAxis; }

image::Image studioEnvironment(uint32_t width) {
    const uint32_t w = std::clamp(width, 16u, 8192u) & ~1u;
    const uint32_t h = w / 2;
    image::Image img(w, h, 3);
    // 2x2 samples per texel: the soft boxes' edges are a few texels wide at 512 and would alias otherwise.
    constexpr float offsets[2] = {0.25f, 0.75f};
    for (uint32_t y = 0; y < h; ++y)
        for (uint32_t x = 0; x < w; ++x) {
            glm::vec3 sum(0);
            for (float oy : offsets)
                for (float ox : offsets) {
                    const float u = (float(x) + ox) / float(w), v = (float(y) + oy) / float(h);
                    // Inverse of u = 0.5 + atan2(d.z, d.x) / 2pi, v = acos(d.y) / pi.
                    const float phi = (u - 0.5f) * 2 * kPi, theta = v * kPi;
                    const glm::vec3 d(std::sin(theta) * std::cos(phi), std::cos(theta), std::sin(theta) * std::sin(phi));
                    sum += studioRadiance(d);
                }
            for (uint32_t c = 0; c < 3; ++c) img.at(x, y, c) = sum[int(c)] * 0.25f;
        }
    return img;
}

}  // namespace prism::scene
