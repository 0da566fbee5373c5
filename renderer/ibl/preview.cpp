#include "ibl/preview.h"

#include <algorithm>
#include <cmath>

#include "core/files.h"
#include "image/codecs.h"

namespace prism::ibl {

namespace {

constexpr float kMiddleGrey = 0.18f;
constexpr float kGapGrey = 0.12f;

struct Layout {
    uint32_t cell = 0, gap = 0, rows = 0, columns = 0;
    uint32_t width() const { return columns * cell + (columns + 1) * gap; }
    uint32_t height() const { return rows * cell + (rows + 1) * gap; }
    uint32_t x(uint32_t column) const { return gap + column * (cell + gap); }
    uint32_t y(uint32_t row) const { return gap + row * (cell + gap); }
};

Layout layout(const BakeResult& r) {
    Layout l;
    const bool env = !r.specular.levels.empty();
    l.cell = env ? std::min(r.specular.size, kPreviewMaxCell) : std::min(std::max(r.lutSize, 1u), kPreviewMaxCell);
    l.cell = std::max(l.cell, 1u);
    l.gap = std::max(2u, l.cell / 32);
    l.columns = env ? 6 : (r.sheenLut.empty() ? 1 : 2);
    l.rows = env ? uint32_t(r.specular.levels.size() + r.sheen.levels.size()) + 2 : 1;
    return l;
}

float luminance(const float* rgb) { return 0.2126f * rgb[0] + 0.7152f * rgb[1] + 0.0722f * rgb[2]; }

// The log-average luminance of the environment (Reinhard et al. 2002's key: exp of the mean log), over specular
// mip 0, the environment itself; black texels count as the dimmest lit one (log 0 is no number). An arithmetic mean had been
// the sun's: a 1e6 sun of a few texels put the rest of the sheet at 5/255. A plain texel average (cube texels
// near face corners cover less solid angle, which does not matter for an exposure).
float keyLuminance(const BakeResult& r) {
    if (r.specular.levels.empty()) return 0.0f;
    const std::vector<float>& level = r.specular.levels[0];
    double brightest = 0.0, dimmest = HUGE_VAL;  // of the lit, finite texels
    for (size_t i = 0; i + 3 < level.size(); i += 4)
        if (const float y = luminance(&level[i]); std::isfinite(y) && y > 0) {
            brightest = std::max(brightest, double(y));
            dimmest = std::min(dimmest, double(y));
        }
    if (!(brightest > 0)) return 0.0f;
    double sumLog = 0.0;
    size_t n = 0;
    for (size_t i = 0; i + 3 < level.size(); i += 4, ++n) {
        const float y = luminance(&level[i]);
        sumLog += std::log(!std::isfinite(y) ? brightest : y > 0 ? double(y) : dimmest);
    }
    return float(std::exp(sumLog / double(n)));
}

float toneMap(float v, float exposure) {
    if (!std::isfinite(v) || v <= 0) return 0.0f;
    const float x = v * exposure;
    return image::linearToSrgb(x / (1.0f + x));
}

// Copies face `face` of level m of a cube into the cell at (column, row), nearest-scaled to the cell size.
void drawFace(image::Image& sheet, const Layout& l, const CubeMips& cube, uint32_t m, uint32_t face, uint32_t column,
              uint32_t row, float exposure) {
    const uint32_t n = cube.levelSize(m);
    const float* texels = cube.levels[m].data() + size_t(face) * n * n * 4;
    for (uint32_t y = 0; y < l.cell; ++y) {
        const uint32_t sy = uint32_t(uint64_t(y) * n / l.cell);
        for (uint32_t x = 0; x < l.cell; ++x) {
            const uint32_t sx = uint32_t(uint64_t(x) * n / l.cell);
            const float* t = texels + (size_t(sy) * n + sx) * 4;
            for (uint32_t c = 0; c < 3; ++c) sheet.at(l.x(column) + x, l.y(row) + y, c) = toneMap(t[c], exposure);
        }
    }
}

void drawLut(image::Image& sheet, const Layout& l, uint32_t n, const std::vector<float>& lut, uint32_t row,
             uint32_t column) {
    if (!n) return;
    for (uint32_t y = 0; y < l.cell; ++y) {
        const uint32_t sy = uint32_t(uint64_t(y) * n / l.cell);
        for (uint32_t x = 0; x < l.cell; ++x) {
            const uint32_t sx = uint32_t(uint64_t(x) * n / l.cell);
            const size_t k = (size_t(sy) * n + sx) * 2;
            sheet.at(l.x(column) + x, l.y(row) + y, 0) = std::clamp(lut[k], 0.0f, 1.0f);
            sheet.at(l.x(column) + x, l.y(row) + y, 1) = std::clamp(lut[k + 1], 0.0f, 1.0f);
            sheet.at(l.x(column) + x, l.y(row) + y, 2) = 0.0f;
        }
    }
}

}  // namespace

std::pair<uint32_t, uint32_t> previewSize(const BakeResult& r) {
    const Layout l = layout(r);
    return {l.width(), l.height()};
}

image::Image previewImage(const BakeResult& r) {
    const Layout l = layout(r);
    image::Image sheet(l.width(), l.height(), 3, kGapGrey);
    const float key = keyLuminance(r);
    const float exposure = key > 0 ? kMiddleGrey / key : 1.0f;
    uint32_t row = 0;
    if (!r.specular.levels.empty()) {
        for (uint32_t m = 0; m < r.specular.levels.size(); ++m, ++row)
            for (uint32_t f = 0; f < 6; ++f) drawFace(sheet, l, r.specular, m, f, f, row, exposure);
        if (!r.irradiance.levels.empty())
            for (uint32_t f = 0; f < 6; ++f) drawFace(sheet, l, r.irradiance, 0, f, f, row, exposure);
        ++row;
        for (uint32_t m = 0; m < r.sheen.levels.size(); ++m, ++row)
            for (uint32_t f = 0; f < 6; ++f) drawFace(sheet, l, r.sheen, m, f, f, row, exposure);
    }
    drawLut(sheet, l, r.lutSize, r.lut, row, 0);
    if (!r.sheenLut.empty()) drawLut(sheet, l, r.sheenLutSize, r.sheenLut, row, 1);
    return sheet;
}

Result<std::vector<uint8_t>> encodePreview(const fs::path& path, const BakeResult& r) {
    if (r.specular.levels.empty() && r.lut.empty()) return fail("%s: nothing to preview", path.c_str());
    if (image::formatFromExtension(path) != image::FileFormat::Png)
        return fail("%s: the preview is a PNG (give a .png name)", path.c_str());
    return image::detail::encodePng(previewImage(r), {}, path.string());
}

Status writePreview(const fs::path& path, const BakeResult& r) {
    auto bytes = encodePreview(path, r);
    if (!bytes) return std::move(bytes).takeError();
    return writeFileAtomic(path, *bytes);
}

}  // namespace prism::ibl
