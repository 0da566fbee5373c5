// KTX2 textures (Khronos KTX 2.0): 2D, cube maps (6 faces) and arrays of either, with mip levels, in the
// uncompressed formats the IBL baker produces. Written with a Basic Data Format Descriptor (Khronos Data
// Format 1.3), no supercompression, and a KTXwriter key; read back with full bounds checks.
//
// Level data layout (KTX2 order): for each layer, for each face (+X -X +Y -Y +Z -Z), the image of that level,
// rows top to bottom, texels packed (no row padding). layers = 0 means "not an array" (one layer).
#pragma once
#include <vulkan/vulkan_core.h>

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "image/image.h"

namespace prism::image {

struct Ktx2Texture {
    VkFormat format = VK_FORMAT_UNDEFINED;
    uint32_t width = 0, height = 0;
    uint32_t layers = 0;  // 0 = not an array; otherwise the array size
    uint32_t faces = 1;   // 1, or 6 for a cube map (then width == height)
    std::vector<std::vector<uint8_t>> levels;  // levels[l]: every layer and face of mip level l
    // Key/value metadata. On write, entries are sorted by key and "KTXwriter" is added if absent; on read, as
    // stored (values without their terminating NUL).
    std::vector<std::pair<std::string, std::string>> keyValues;

    uint32_t levelCount() const { return uint32_t(levels.size()); }
    uint32_t layerCount() const { return layers ? layers : 1; }  // images per face in each level
    uint32_t levelWidth(uint32_t level) const { return width >> level ? width >> level : 1; }
    uint32_t levelHeight(uint32_t level) const { return height >> level ? height >> level : 1; }
    size_t imageBytes(uint32_t level) const;  // one face of one layer
    size_t levelBytes(uint32_t level) const;  // what levels[level].size() must be
};

// Formats this module writes and reads: R16G16B16A16_SFLOAT, R32G32B32A32_SFLOAT, R16G16_SFLOAT,
// E5B9G9R9_UFLOAT_PACK32, B10G11R11_UFLOAT_PACK32, R8G8B8A8_UNORM, R8G8B8A8_SRGB.
bool isSupportedFormat(VkFormat format);
uint32_t texelBytes(VkFormat format);     // 0 if unsupported
uint32_t formatChannels(VkFormat format);  // colour channels the format stores (2, 3 or 4); 0 if unsupported
bool formatIsFloat(VkFormat format);
const char* formatName(VkFormat format);                    // "R16G16B16A16_SFLOAT"; "VkFormat(N)" otherwise
std::optional<VkFormat> parseFormat(std::string_view name);  // accepts the names above, with or without VK_FORMAT_
std::vector<VkFormat> supportedFormats();

// Texel conversion. The image's channels map to the format's in order (R, G, B, A): a 1-channel image is grey
// (replicated to R, G, B), missing colour channels are 0, a missing alpha is 1, extra channels are dropped.
// SRGB formats sRGB-encode the colour channels. Each packer rounds to nearest (see image/pack.h).
std::vector<uint8_t> encodeTexels(const Image& image, VkFormat format);
// Inverse: an image with formatChannels(format) channels (SRGB formats decoded to linear).
Image decodeTexels(std::span<const uint8_t> bytes, uint32_t width, uint32_t height, VkFormat format);

// Builds a texture from float images: images[level][layer * faces + face], each of the level's size
// (width >> level, at least 1). Checks sizes and counts; errors name `name`.
Result<Ktx2Texture> buildTexture(VkFormat format, uint32_t layers, uint32_t faces,
                                 const std::vector<std::vector<Image>>& images, const std::string& name = "texture");
// The same from packed float levels: levels[l] holds the level's layers x faces images in KTX2 order, each
// (width >> l) x (height >> l) texels of `channels` floats (a baked cube's mips, without a copy per face).
Result<Ktx2Texture> buildTexture(VkFormat format, uint32_t layers, uint32_t faces, uint32_t width, uint32_t height,
                                 uint32_t channels, std::span<const std::vector<float>> levels,
                                 const std::string& name = "texture");
// One image of a texture, decoded (level, layer, face must be in range).
Image textureImage(const Ktx2Texture& texture, uint32_t level, uint32_t layer = 0, uint32_t face = 0);

// The first image of a texture (in level, layer, face order) that holds a NaN or an infinity, and how many of its
// samples do; by the stored bits (half, float, 10- and 11-bit floats), without decoding. RGB9E5 and UNORM formats
// cannot hold either.
struct NonFiniteImage {
    uint32_t level = 0, layer = 0, face = 0;
    uint64_t samples = 0;
};
std::optional<NonFiniteImage> findNonFinite(const Ktx2Texture& texture);

// Checks a texture's shape (format, sizes, faces, level count and byte sizes); errors start with `name`.
Status validateTexture(const Ktx2Texture& texture, const std::string& name);

Result<std::vector<uint8_t>> encodeKtx2(const Ktx2Texture& texture, const std::string& name = "texture");
Status writeKtx2(const fs::path& path, const Ktx2Texture& texture);  // atomic
Result<Ktx2Texture> decodeKtx2(std::span<const uint8_t> bytes, const std::string& name);
Result<Ktx2Texture> readKtx2(const fs::path& path);

}  // namespace prism::image
