// The tangent frame against real geometry, pixel by pixel, on the Khronos test models made for it (../shared).
// NormalTangentTest and NormalTangentMirrorTest place flat tiles with a normal map (in several UV orientations,
// mirrored ones included) next to tiles whose bump is real geometry. Seen from the front, the shading normal of
// each normal-mapped tile must equal the geometry tile's at the same offset from the tile centre. This is run
// for every tangent source the renderer has: the model's own TANGENT (MikkTSpace, the mirror test), tangents
// generated (scene/tangents.h: on import, and in place of the mirror test's own), and the per-pixel frame from
// derivatives (no tangents at all).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "render_fixture.h"
#include "scene/gltf.h"
#include "scene/tangents.h"
#include "shared/frame.h"

namespace prism {
namespace {

namespace fs = std::filesystem;

const fs::path kModels = fs::path(PRISM_SHARED_DIR) / "assets" / "models";

// Tile layout, read from the models' flat quads (x of each tile's centre) and bump vertices (rows at y).
struct Layout {
    std::vector<float> geometryX;            // centres of the tiles whose bump is geometry
    std::vector<std::vector<float>> mappedX;  // per geometry tile, the centres of its normal-mapped copies
};
const float kRowsY[] = {-0.8f, -0.4f, 0.0f, 0.4f, 0.8f};
constexpr float kBumpRadius = 0.095f;  // the geometry bumps' footprint

const Layout kNormalTangentTest{{-0.96f, -0.16f, 0.64f}, {{-0.64f}, {0.16f}, {0.96f}}};
// Columns: geometry, normal map, V mirrored, U mirrored.
const Layout kMirrorTest{{-1.275f, 0.3f}, {{-0.955f, -0.629f, -0.291f}, {0.62f, 0.941f, 1.264f}}};

enum class Tangents { AsImported, Regenerated, Derivatives };

struct Errors {
    double meanDeg = 0, p95Deg = 0;
    size_t samples = 0;
};

// World-space shading normals in a front orthographic view, then the angle between each mapped tile's normal and
// the geometry tile's at the same offset, over the bump's disc (inner 85%: its rim is a crease in the geometry).
Errors tileErrors(const fs::path& file, const Layout& layout, Tangents tangents) {
    Errors e;
    auto model = scene::importGltf(file);
    EXPECT_TRUE(model.ok()) << (model.ok() ? "" : model.error());
    if (!model) return e;
    if (tangents == Tangents::Derivatives)
        for (scene::Mesh& mesh : model->meshes)
            for (scene::Primitive& p : mesh.primitives) p.hasTangents = false;  // the shader's per-pixel frame
    if (tangents == Tangents::Regenerated)  // the model's own TANGENT replaced by scene/tangents.h's
        for (scene::Mesh& mesh : model->meshes)
            for (scene::Primitive& p : mesh.primitives) scene::generateTangents(p.vertices, p.indices, 0);

    constexpr uint32_t kW = 600, kH = 480;
    constexpr float kYmag = 1.25f;
    const float xmag = kYmag * float(kW) / float(kH);
    scene::Scene s = test::blankScene(kW, kH);
    scene::appendModel(s.model, std::move(*model), glm::mat4(1));
    s.camera = test::frontOrtho(kYmag);
    passes::RenderOptions ro;
    ro.debugView = gpu::kDebugWorldNormal;
    const test::Rendered r = test::renderScene(s, false, ro);
    EXPECT_FALSE(r.hdr.empty());
    if (r.hdr.empty()) return e;

    auto normalAt = [&](float x, float y) {
        const auto px = uint32_t(std::clamp((x / xmag * 0.5f + 0.5f) * float(kW), 0.0f, float(kW - 1)));
        const auto py = uint32_t(std::clamp((0.5f - y / kYmag * 0.5f) * float(kH), 0.0f, float(kH - 1)));
        return glm::vec3(r.hdr.at(px, py, 0), r.hdr.at(px, py, 1), r.hdr.at(px, py, 2));
    };
    std::vector<double> angles;
    const float radius = 0.85f * kBumpRadius, step = 2.0f * xmag / float(kW);
    for (size_t g = 0; g < layout.geometryX.size(); ++g)
        for (float y : kRowsY)
            for (float mx : layout.mappedX[g])
                for (float dy = -radius; dy <= radius; dy += step)
                    for (float dx = -radius; dx <= radius; dx += step) {
                        if (dx * dx + dy * dy > radius * radius) continue;
                        const glm::vec3 a = normalAt(layout.geometryX[g] + dx, y + dy);
                        const glm::vec3 b = normalAt(mx + dx, y + dy);
                        if (glm::length(a) < 0.5f || glm::length(b) < 0.5f) {  // not geometry: layout is off
                            ADD_FAILURE() << file.filename() << ": no surface at tile " << mx << ", " << y;
                            return e;
                        }
                        const double c = glm::dot(glm::normalize(a), glm::normalize(b));
                        angles.push_back(std::acos(std::clamp(c, -1.0, 1.0)) * 180.0 / 3.14159265358979);
                    }
    e.samples = angles.size();
    if (angles.empty()) return e;
    for (double a : angles) e.meanDeg += a / double(angles.size());
    std::sort(angles.begin(), angles.end());
    e.p95Deg = angles[angles.size() * 95 / 100];
    return e;
}

struct Case {
    const char* name;
    const char* model;
    const Layout* layout;
    Tangents tangents;
};
void PrintTo(const Case& c, std::ostream* os) { *os << c.name; }

class NormalMapTiles : public ::testing::TestWithParam<Case> {};

TEST_P(NormalMapTiles, MatchTheGeometryTiles) {
    const Case& c = GetParam();
    const fs::path file = kModels / c.model / "glTF-Binary" / (std::string(c.model) + ".glb");
    const Errors e = tileErrors(file, *c.layout, c.tangents);
    std::printf("%s: %zu samples, mean %.2f deg, 95th percentile %.2f deg\n", c.name, e.samples, e.meanDeg,
                e.p95Deg);
    RecordProperty("mean_deg", std::to_string(e.meanDeg));
    ASSERT_GT(e.samples, 5000u);
    // A swapped, negated or rotated frame puts whole tiles tens of degrees off; a correct one leaves the bake's
    // and the tessellation's differences, a few degrees.
    EXPECT_LT(e.meanDeg, 4.0);
    EXPECT_LT(e.p95Deg, 10.0);
}

INSTANTIATE_TEST_SUITE_P(
    Shared, NormalMapTiles,
    ::testing::Values(Case{"generated", "NormalTangentTest", &kNormalTangentTest, Tangents::AsImported},
                      Case{"derivatives", "NormalTangentTest", &kNormalTangentTest, Tangents::Derivatives},
                      Case{"mirror_shipped", "NormalTangentMirrorTest", &kMirrorTest, Tangents::AsImported},
                      Case{"mirror_generated", "NormalTangentMirrorTest", &kMirrorTest, Tangents::Regenerated},
                      Case{"mirror_derivatives", "NormalTangentMirrorTest", &kMirrorTest, Tangents::Derivatives}),
    [](const ::testing::TestParamInfo<Case>& i) { return std::string(i.param.name); });

}  // namespace
}  // namespace prism
