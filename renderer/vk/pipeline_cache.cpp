#include "vk/pipeline_cache.h"

#include <cstdlib>
#include <cstring>
#include <vector>

#include "core/files.h"
#include "core/log.h"
#include "vk/check.h"
#include "vk/context.h"

namespace prism::vk {

std::filesystem::path resolveCacheDir(const std::filesystem::path& explicitDir) {
    if (!explicitDir.empty()) return explicitDir;
    if (const char* p = std::getenv("PRISM_CACHE_DIR"); p && *p) return p;
    if (const char* x = std::getenv("XDG_CACHE_HOME"); x && *x) return std::filesystem::path(x) / "prism";
    if (const char* h = std::getenv("HOME"); h && *h) return std::filesystem::path(h) / ".cache" / "prism";
    return {};
}

namespace {

// True when `data` starts with a valid VkPipelineCacheHeaderVersionOne for this device.
bool headerMatches(const std::vector<uint8_t>& data, const VkPhysicalDeviceProperties& p) {
    VkPipelineCacheHeaderVersionOne h;
    if (data.size() < sizeof h) return false;
    std::memcpy(&h, data.data(), sizeof h);
    return h.headerSize >= sizeof h && h.headerVersion == VK_PIPELINE_CACHE_HEADER_VERSION_ONE &&
           h.vendorID == p.vendorID && h.deviceID == p.deviceID &&
           std::memcmp(h.pipelineCacheUUID, p.pipelineCacheUUID, VK_UUID_SIZE) == 0;
}

}  // namespace

PipelineCache::PipelineCache(Context& ctx, std::filesystem::path dir) : ctx_(ctx) {
    const VkPhysicalDeviceProperties& p = ctx.properties();
    std::vector<uint8_t> initial;
    if (!dir.empty()) {
        char name[128];
        std::snprintf(name, sizeof name, "pipelines-%04x-%04x-%08x-", p.vendorID, p.deviceID, p.driverVersion);
        std::string uuid;
        for (uint8_t b : p.pipelineCacheUUID) {
            char hex[3];
            std::snprintf(hex, sizeof hex, "%02x", b);
            uuid += hex;
        }
        file_ = dir / (std::string(name) + uuid + ".bin");
        if (auto data = readFile(file_)) {
            if (headerMatches(*data, p)) {
                initial = std::move(*data);
                loaded_ = true;
                loadedHash_ = hash64(initial);
                loadedSize_ = initial.size();
            } else {
                PRISM_WARN("%s: pipeline cache is corrupt or from another driver; rebuilding it", file_.c_str());
            }
        }
    }
    VkPipelineCacheCreateInfo info{VK_STRUCTURE_TYPE_PIPELINE_CACHE_CREATE_INFO};
    info.initialDataSize = initial.size();
    info.pInitialData = initial.empty() ? nullptr : initial.data();
    if (vkCreatePipelineCache(ctx.device(), &info, nullptr, &cache_) != VK_SUCCESS) {
        // A driver may still reject data whose header we accepted: start empty rather than fail.
        PRISM_WARN("%s: pipeline cache rejected by the driver; rebuilding it", file_.c_str());
        info.initialDataSize = 0;
        info.pInitialData = nullptr;
        loaded_ = false;
        loadedSize_ = 0;
        VK_CHECK(vkCreatePipelineCache(ctx.device(), &info, nullptr, &cache_));
    }
}

PipelineCache::~PipelineCache() {
    if (cache_) vkDestroyPipelineCache(ctx_.device(), cache_, nullptr);
}

Status PipelineCache::save() {
    if (file_.empty() || !cache_) return {};
    size_t size = 0;
    VK_CHECK(vkGetPipelineCacheData(ctx_.device(), cache_, &size, nullptr));
    std::vector<uint8_t> data(size);
    VK_CHECK(vkGetPipelineCacheData(ctx_.device(), cache_, &size, data.data()));
    data.resize(size);
    // Unchanged since it was read (every pipeline was a hit; on lavapipe the data is its header alone): no
    // write, so a read-only cache that holds everything is no warning on every run.
    if (loaded_ && size == loadedSize_ && hash64(data) == loadedHash_) return {};
    std::error_code ec;
    std::filesystem::create_directories(file_.parent_path(), ec);
    if (ec) return fail("%s: cannot create pipeline cache directory: %s", file_.parent_path().c_str(), ec.message().c_str());
    return writeFileAtomic(file_, data);
}

}  // namespace prism::vk
