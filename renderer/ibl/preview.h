// A contact sheet of a bake for a person to look at (prism-bake --preview FILE.png), 8-bit sRGB PNG:
//   one row per specular mip: the six faces +X -X +Y -Y +Z -Z left to right, each scaled with nearest filtering
//     to the cell size (the mip-0 face size, at most kPreviewMaxCell), so blur is seen, not shrinkage;
//   one row with the six irradiance faces;
//   with --sheen, one row per sheen mip after the irradiance row, like the specular rows;
//   one row with the BRDF LUT (R = A, G = B, shown as stored, x = n.v to the right, roughness downwards), and
//     with --sheen the sheen LUT beside it (R = DFG, G = E).
// Cells are separated by a thin dark-grey gap; nothing is labelled (position says what a cell is). Radiance is
// tone mapped with an exposure that puts the environment's mean luminance at middle grey (0.18), then
// Reinhard x / (1 + x) and the sRGB curve. A --lut-only bake shows the LUT row alone. Deterministic; atomic.
#pragma once
#include "core/files.h"
#include "core/result.h"
#include "ibl/bake.h"
#include "image/image.h"

namespace prism::ibl {

inline constexpr uint32_t kPreviewMaxCell = 256;  // cells of bigger cubes are nearest-downscaled to this

// The sheet as an RGB image of display values (radiance already tone mapped and sRGB-encoded, in [0, 1]).
image::Image previewImage(const BakeResult& result);
// Its size for a bake, without making it: {width, height}.
std::pair<uint32_t, uint32_t> previewSize(const BakeResult& result);
// The sheet as PNG bytes, named `path` in its errors (which must end in .png).
Result<std::vector<uint8_t>> encodePreview(const fs::path& path, const BakeResult& result);
Status writePreview(const fs::path& path, const BakeResult& result);

}  // namespace prism::ibl
