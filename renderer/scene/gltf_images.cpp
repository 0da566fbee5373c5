// Image decoding: the main cost of loading a textured model (DamagedHelmet: five 2048^2 JPEGs), so images are
// decoded by a small pool of std::threads, one image at a time each.
//
// 8-bit PNGs and JPEGs (nearly every glTF texture) go straight from stb_image (the decoder prism_image uses) to
// RGBA8: prism_image's decodeImage returns float samples, and the float detour (allocate, convert, clamp,
// convert back) measured 3.5x the decode itself (DamagedHelmet: 1.40 s vs 0.40 s on one core). Everything else
// (16-bit PNG) and every failure goes through image::decodeImage, so sizes are checked and messages are the
// project's.
#include <algorithm>
#include <atomic>
#include <cctype>
#include <climits>
#include <cmath>
#include <cstring>
#include <thread>

#include <stb_image.h>

#include "config.h"
#include "core/huge_pages.h"
#include "image/image.h"
#include "scene/gltf_accessors.h"
#include "scene/gltf_internal.h"

namespace prism::scene::gltf {

namespace {

// prism_image's float samples (PNG/JPEG: stored code / max code) back to 8 bits; grey and grey+alpha are
// replicated to RGB, a missing alpha is opaque.
void toRgba8(const image::Image& img, std::vector<uint8_t>& out) {
    const size_t pixels = size_t(img.width) * img.height;
    out.resize(pixels * 4);
    const uint32_t c = img.channels;
    const float* s = img.pixels.data();
    auto q = [](float v) { return uint8_t(std::clamp(v, 0.0f, 1.0f) * 255.0f + 0.5f); };
    for (size_t p = 0; p < pixels; ++p, s += c) {
        uint8_t* d = &out[4 * p];
        if (c >= 3) {
            d[0] = q(s[0]), d[1] = q(s[1]), d[2] = q(s[2]);
            d[3] = c == 4 ? q(s[3]) : 255;
        } else {
            d[0] = d[1] = d[2] = q(s[0]);
            d[3] = c == 2 ? q(s[1]) : 255;
        }
    }
}

// The fast path; false when the image needs decodeImage (16-bit, unusual size, truncated, or stb failed).
bool decodeRgba8(std::span<const uint8_t> bytes, image::FileFormat format, TextureImage& out) {
    if (bytes.size() > size_t(INT_MAX)) return false;
    const int len = int(bytes.size());
    int w = 0, h = 0, comp = 0;
    if (!stbi_info_from_memory(bytes.data(), len, &w, &h, &comp)) return false;
    if (format == image::FileFormat::Png && stbi_is_16_bit_from_memory(bytes.data(), len)) return false;
    if (format == image::FileFormat::Jpeg && !image::jpegReachesEnd(bytes)) return false;  // decodeImage says so
    if (w <= 0 || h <= 0 || uint32_t(w) > config::kMaxImageSide || uint32_t(h) > config::kMaxImageSide) return false;
    int x = 0, y = 0, n = 0;
    stbi_uc* data = stbi_load_from_memory(bytes.data(), len, &x, &y, &n, 4);
    if (!data) return false;
    if (x != w || y != h) {
        stbi_image_free(data);
        return false;
    }
    out.width = uint32_t(x);
    out.height = uint32_t(y);
    // Advised for huge pages before the copy touches it: a 2048² texture is 4k fresh 4 KiB pages otherwise.
    out.rgba8 = core::hugePageCopy(std::span<const uint8_t>(data, size_t(x) * size_t(y) * 4));
    stbi_image_free(data);
    return true;
}

// Why a data URI image has no bytes: tinygltf decodes only data URIs that start with one of a few fixed headers
// (IsDataURI in tiny_gltf.h: "data:image/png;base64," and "data:image/jpeg;base64," among them) and takes any
// other URI for a file name. So the media type (data:TYPE[;parameters][;base64],DATA) names the problem: a
// KTX2 or WebP one had been reported as an "empty data URI".
std::string unreadDataUri(const std::string& name, const std::string& uri) {
    const size_t end = uri.find_first_of(";,", 5);
    std::string type = uri.substr(5, end == std::string::npos ? std::string::npos : end - 5);
    for (char& ch : type) ch = char(std::tolower(static_cast<unsigned char>(ch)));
    if (type != "image/png" && type != "image/jpeg")
        return name + ": data URI of type " + (type.empty() ? "(none)" : type) +
               " is not supported (PNG or JPEG images only)";
    return name + ": data URI not read (only base64 ones that start 'data:image/png;base64,' or "
                  "'data:image/jpeg;base64,' are)";
}

Status decodeOne(const Loaded& loaded, int source, TextureImage& out) {
    const tinygltf::Image& src = loaded.model.images[size_t(source)];
    const std::string name = "image " + std::to_string(source) + " '" + out.name + "'";
    std::span<const uint8_t> bytes;
    if (src.bufferView >= 0) {
        auto view = viewBytes(loaded.model, src.bufferView);
        if (!view) return fail("%s: %s", name.c_str(), view.error().c_str());
        bytes = {view->first, view->second};
    } else {
        bytes = loaded.encoded[size_t(source)];
        if (bytes.empty()) {
            if (src.uri.compare(0, 5, "data:") == 0) return Error{unreadDataUri(name, src.uri)};
            // Found but not read (tinygltf skips such an image): why, as the reader said it.
            for (const auto& [path, why] : loaded.readErrors)
                if (std::filesystem::path(path).filename() == std::filesystem::path(src.uri).filename())
                    return fail("image file '%s': %s", src.uri.c_str(), why.c_str());
            return fail("missing image file '%s'", src.uri.c_str());
        }
    }
    const image::FileFormat format = image::detectFormat(bytes);
    if (format != image::FileFormat::Png && format != image::FileFormat::Jpeg)
        return fail("%s: not a PNG or JPEG image (%s)", name.c_str(),
                    format == image::FileFormat::Unknown ? "unrecognised" : image::formatName(format));
    if (decodeRgba8(bytes, format, out)) return {};
    auto decoded = image::decodeImage(bytes, name);
    if (!decoded) return std::move(decoded).takeError();
    out.width = decoded->image.width;
    out.height = decoded->image.height;
    toRgba8(decoded->image, out.rgba8);
    return {};
}

}  // namespace

Status decodeImages(const Loaded& loaded, const std::vector<int>& imageSources, Model& model) {
    const size_t count = imageSources.size();
    if (count == 0) return {};
    std::vector<std::string> errors(count);
    std::atomic<size_t> next{0};
    auto worker = [&] {
        for (size_t i; (i = next.fetch_add(1)) < count;) {
            Status s = decodeOne(loaded, imageSources[i], model.images[i]);
            if (!s) errors[i] = s.error();
        }
    };
    const size_t threads = std::min<size_t>(count, std::max(1u, std::thread::hardware_concurrency()));
    std::vector<std::thread> pool;
    for (size_t t = 1; t < threads; ++t) pool.emplace_back(worker);
    worker();  // the calling thread is one of the workers
    for (std::thread& t : pool) t.join();
    for (const std::string& e : errors)
        if (!e.empty()) return Error{e};  // the first failing image, in image order (deterministic)
    return {};
}

}  // namespace prism::scene::gltf
