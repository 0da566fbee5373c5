// Tone mapping: the shared functions (shaders/shared/tonemap.h, compiled as C++ here) against values worked out
// independently from the published definitions, and the whole GPU path (exposure, tone mapper, sRGB encode in
// the composite pass) against those functions, pixel for pixel.
#include <gtest/gtest.h>

#include <cmath>
#include <glm/gtc/matrix_transform.hpp>

#include "render_fixture.h"
#include "scene/procedural.h"
#include "shared/tonemap.h"

namespace prism {
namespace {

// Khronos PBR Neutral: below the compression start the curve is the identity minus a fixed offset of 0.04
// (for min channel >= 0.08) or x - 6.25 x^2 (below); hue is kept (channel ratios after the offset).
TEST(ToneMap, KhronosNeutralFollowsItsDefinition) {
    const glm::vec3 a = gpu::toneKhronosNeutral(glm::vec3(0.5f, 0.3f, 0.2f));
    EXPECT_NEAR(a.x, 0.46f, 1e-6f);
    EXPECT_NEAR(a.y, 0.26f, 1e-6f);
    EXPECT_NEAR(a.z, 0.16f, 1e-6f);
    const float x = 0.05f;  // min channel below 0.08: offset x - 6.25 x^2
    const glm::vec3 b = gpu::toneKhronosNeutral(glm::vec3(0.3f, x, 0.2f));
    EXPECT_NEAR(b.y, x - (x - 6.25f * x * x), 1e-6f);
    // Above the start of compression peaks approach 1 but never reach it, and grey stays grey.
    const glm::vec3 c = gpu::toneKhronosNeutral(glm::vec3(100.0f));
    EXPECT_LT(c.x, 1.0f);
    EXPECT_GT(c.x, 0.99f);
    EXPECT_FLOAT_EQ(c.x, c.z);
}

// three.js ACESFilmicToneMapping, evaluated here in double precision from its published constants: input x 1/0.6,
// sRGB->AP1 (row-major as in the source), RRT+ODT rational fit, AP1->sRGB, clamp.
glm::dvec3 acesReference(glm::dvec3 c) {
    const double in[3][3] = {{0.59719, 0.35458, 0.04823}, {0.07600, 0.90834, 0.01566}, {0.02840, 0.13383, 0.83777}};
    const double out[3][3] = {{1.60475, -0.53108, -0.07367}, {-0.10208, 1.10813, -0.00605}, {-0.00327, -0.07276, 1.07602}};
    c /= 0.6;
    glm::dvec3 v;
    for (int r = 0; r < 3; ++r) v[r] = in[r][0] * c.x + in[r][1] * c.y + in[r][2] * c.z;
    for (int i = 0; i < 3; ++i) {
        const double a = v[i] * (v[i] + 0.0245786) - 0.000090537;
        const double b = v[i] * (0.983729 * v[i] + 0.4329510) + 0.238081;
        v[i] = a / b;
    }
    glm::dvec3 o;
    for (int r = 0; r < 3; ++r) o[r] = std::clamp(out[r][0] * v.x + out[r][1] * v.y + out[r][2] * v.z, 0.0, 1.0);
    return o;
}

TEST(ToneMap, AcesIsThreeJsFilmic) {
    for (glm::vec3 c : {glm::vec3(0.18f), glm::vec3(1.0f), glm::vec3(4.0f, 1.0f, 0.25f), glm::vec3(0.02f, 0.5f, 2.0f)}) {
        const glm::vec3 got = gpu::toneAces(c);
        const glm::dvec3 want = acesReference(glm::dvec3(c));
        for (int i = 0; i < 3; ++i) EXPECT_NEAR(got[i], want[i], 2e-5) << c.x << "," << c.y << "," << c.z;
    }
    EXPECT_NEAR(gpu::toneAces(glm::vec3(0)).x, 0.0f, 1e-3f);
}

TEST(ToneMap, AgxReinhardNoneAndSrgb) {
    // AgX maps scene black to near black, mid grey to a mid value, and is monotonic and bounded.
    float prev = -1;
    for (float x = 0.0f; x <= 64.0f; x = x < 0.01f ? 0.01f : x * 1.5f) {
        const float y = gpu::toneAgx(glm::vec3(x)).y;
        EXPECT_GE(y, prev);
        EXPECT_LE(y, 1.0f);
        prev = y;
    }
    EXPECT_LT(gpu::toneAgx(glm::vec3(0)).x, 0.01f);
    EXPECT_NEAR(gpu::toneReinhard(glm::vec3(1.0f)).x, 0.5f, 1e-6f);
    EXPECT_NEAR(gpu::toneReinhard(glm::vec3(3.0f)).x, 0.75f, 1e-6f);
    EXPECT_EQ(gpu::toneMap(glm::vec3(2.0f, 0.5f, -1.0f), gpu::kToneNone), glm::vec3(1.0f, 0.5f, 0.0f));
    // IEC 61966-2-1 at known points.
    EXPECT_NEAR(gpu::srgbEncode(0.0f), 0.0f, 1e-7f);
    EXPECT_NEAR(gpu::srgbEncode(0.0031308f), 0.04045f, 1e-5f);
    EXPECT_NEAR(gpu::srgbEncode(0.18f), 0.46135f, 1e-4f);
    EXPECT_NEAR(gpu::srgbEncode(1.0f), 1.0f, 1e-6f);
}

// The GPU path: an unlit plane of known radiance fills the frame; each tone mapper at two exposures must give
// the 8-bit code of srgbEncode(toneMap(radiance * 2^EV)) (within one code: the SRGB attachment rounds on the GPU).
TEST(ToneMap, GpuCompositeMatchesTheSharedFunctions) {
    const glm::vec3 radiance(0.9f, 0.35f, 0.08f);
    const scene::ToneMapper mappers[] = {scene::ToneMapper::Aces, scene::ToneMapper::KhronosNeutral,
                                         scene::ToneMapper::Agx, scene::ToneMapper::Reinhard, scene::ToneMapper::None};
    for (scene::ToneMapper t : mappers)
        for (float ev : {0.0f, 1.5f}) {
            scene::Scene s = test::blankScene(8, 8);
            s.render.tonemap = t;
            s.render.exposure = ev;
            scene::Material m;
            m.unlit = true;
            m.baseColorFactor = glm::vec4(radiance, 1);
            scene::appendModel(s.model, scene::makePlane(10.0f, m),
                               glm::rotate(glm::mat4(1), glm::radians(90.0f), glm::vec3(1, 0, 0)));
            s.camera = test::frontOrtho(1.0f);
            test::Rendered r = test::renderScene(s, true);
            ASSERT_FALSE(r.ldr.empty());
            const glm::vec3 mapped = gpu::toneMap(radiance * std::exp2(ev), uint32_t(t));
            for (int c = 0; c < 3; ++c) {
                const float want = std::round(gpu::srgbEncode(mapped[c]) * 255.0f);
                EXPECT_NEAR(r.ldr.at(4, 4, c) * 255.0f, want, 1.0f)
                    << scene::toneMapperName(t) << " EV " << ev << " channel " << c;
            }
            EXPECT_EQ(r.ldr.at(4, 4, 3), 1.0f);
        }
}

}  // namespace
}  // namespace prism
