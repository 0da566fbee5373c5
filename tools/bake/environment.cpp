#include "environment.h"

#include <algorithm>
#include <cmath>

#include "ibl/bake.h"

namespace prism::bake {

namespace {

constexpr double kPi = 3.14159265358979323846;

struct FaceCoord {
    uint32_t face;
    double s, t;  // [0, 1], s right, t down
};

// The Vulkan spec's cube map face selection and (sc, tc, ma) table.
FaceCoord toFace(double x, double y, double z) {
    const double ax = std::abs(x), ay = std::abs(y), az = std::abs(z);
    double sc, tc, ma;
    uint32_t face;
    if (ax >= ay && ax >= az) {
        face = x >= 0 ? 0 : 1, sc = x >= 0 ? -z : z, tc = -y, ma = ax;
    } else if (ay >= az) {
        face = y >= 0 ? 2 : 3, sc = x, tc = y >= 0 ? z : -z, ma = ay;
    } else {
        face = z >= 0 ? 4 : 5, sc = z >= 0 ? x : -x, tc = -y, ma = az;
    }
    return {face, 0.5 * (sc / ma + 1.0), 0.5 * (tc / ma + 1.0)};
}

}  // namespace

image::Image cubeToEquirect(const image::Ktx2Texture& cube) {
    const uint32_t n = cube.width;
    std::vector<image::Image> faces;
    for (uint32_t f = 0; f < 6; ++f) faces.push_back(image::convertChannels(image::textureImage(cube, 0, 0, f), 3));
    const uint32_t w = 4 * n, h = 2 * n;
    image::Image out(w, h, 3);
    for (uint32_t py = 0; py < h; ++py) {
        // v = acos(d.y) / pi, u = 0.5 + atan2(d.z, d.x) / 2pi, inverted at the pixel centre.
        const double theta = (py + 0.5) / h * kPi;
        for (uint32_t px = 0; px < w; ++px) {
            const double phi = ((px + 0.5) / w - 0.5) * 2.0 * kPi;
            const double x = std::sin(theta) * std::cos(phi), y = std::cos(theta), z = std::sin(theta) * std::sin(phi);
            const FaceCoord c = toFace(x, y, z);
            const image::Image& face = faces[c.face];
            const double fx = c.s * n - 0.5, fy = c.t * n - 0.5;
            const int x0 = int(std::floor(fx)), y0 = int(std::floor(fy));
            const float ax = float(fx - x0), ay = float(fy - y0);
            auto at = [&](int i, int j, uint32_t ch) {
                return face.at(uint32_t(std::clamp(i, 0, int(n) - 1)), uint32_t(std::clamp(j, 0, int(n) - 1)), ch);
            };
            for (uint32_t ch = 0; ch < 3; ++ch) {
                const float top = at(x0, y0, ch) * (1 - ax) + at(x0 + 1, y0, ch) * ax;
                const float bottom = at(x0, y0 + 1, ch) * (1 - ax) + at(x0 + 1, y0 + 1, ch) * ax;
                out.at(px, py, ch) = top * (1 - ay) + bottom * ay;
            }
        }
    }
    return out;
}

Result<Environment> loadEnvironment(const std::string& path) {
    auto bytes = readFile(path);
    if (!bytes) return std::move(bytes).takeError();
    Environment env;
    env.file = path;
    env.hash = hex64(hash64(*bytes));
    env.format = image::detectFormat(*bytes);
    if (env.format == image::FileFormat::Png || env.format == image::FileFormat::Jpeg)
        return fail("%s: %s is not a high-dynamic-range environment (give an .hdr or .exr equirect or a KTX2 cube)",
                    path.c_str(), image::formatName(env.format));

    if (env.format == image::FileFormat::Ktx2) {
        auto texture = image::decodeKtx2(*bytes, path);
        if (!texture) return std::move(texture).takeError();
        if (texture->faces == 6) {
            if (texture->layers > 1)
                return fail("%s: a cube map array (%u layers); give a single cube", path.c_str(), texture->layers);
            if (texture->width < kMinEquirectWidth / 4)
                return fail("%s: cube faces of %ux%u are too small for an environment", path.c_str(), texture->width,
                            texture->width);
            if (texture->width > kMaxCubeInputSize)
                return fail("%s: cube faces of %ux%u are larger than %u", path.c_str(), texture->width, texture->width,
                            kMaxCubeInputSize);
            env.kind = "cube";
            env.width = env.height = texture->width;
            env.equirect = cubeToEquirect(*texture);
            env.badPixels = image::clampBadPixels(env.equirect);
            if (env.badPixels)
                env.warnings.push_back(path + ": " + std::to_string(env.badPixels) +
                                       " bad pixels (" + image::kBadPixelRule + ")");
            return env;
        }
        // A 2-D texture is no environment prism-bake takes (ENV is an .hdr/.exr equirect or a KTX2 cube): a
        // bake's brdf_lut.ktx2 had been baked as a sky, stretched to 2:1.
        if (texture->layers > 1)
            return fail("%s: is a KTX2 array texture (%u layers), not a cube map (give an .hdr or .exr equirect or a "
                        "KTX2 cube)", path.c_str(), texture->layers);
        return fail("%s: is a 2-D KTX2 texture (%ux%u %s), not a cube map (give an .hdr or .exr equirect or a KTX2 "
                    "cube)", path.c_str(), texture->width, texture->height, image::formatName(texture->format));
    }

    image::ReadOptions read;
    read.warnBadPixels = false;  // a warning of the bake's own, below: with the others on stderr and in --json
    auto loaded = image::decodeImage(*bytes, path, read);
    if (!loaded) return std::move(loaded).takeError();
    env.kind = "equirect";
    env.badPixels = loaded->badPixels;
    if (env.badPixels)
        env.warnings.push_back(path + ": " + std::to_string(env.badPixels) + " bad pixels (" + image::kBadPixelRule +
                               ")");
    image::Image& img = loaded->image;
    env.width = img.width, env.height = img.height;
    if (img.width < kMinEquirectWidth || img.height < kMinEquirectHeight)
        return fail("%s: %ux%u is too small for an environment (at least %ux%u)", path.c_str(), img.width,
                    img.height, kMinEquirectWidth, kMinEquirectHeight);
    if (std::string w = ibl::equirectShapeWarning(path, img.width, img.height); !w.empty())
        env.warnings.push_back(std::move(w));
    env.equirect = img.channels >= 3 ? std::move(img) : image::convertChannels(img, 3);
    return env;
}

}  // namespace prism::bake
