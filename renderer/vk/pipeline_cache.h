// On-disk VkPipelineCache. lavapipe JIT-compiles every pipeline with LLVM (20-30 ms each), so start-up time
// depends on reusing the cache. The file name carries the device's pipelineCacheUUID, vendor/device ID and driver
// version, and the header is checked again on load: a cache from another driver, or a corrupt file, is ignored
// (and overwritten on save).
#pragma once
#include <vulkan/vulkan.h>

#include <filesystem>

#include "core/result.h"

namespace prism::vk {

class Context;

// $PRISM_CACHE_DIR, else $XDG_CACHE_HOME/prism, else ~/.cache/prism; an explicit path wins.
std::filesystem::path resolveCacheDir(const std::filesystem::path& explicitDir);

class PipelineCache {
public:
    // An empty dir disables loading and saving (an in-memory cache is still used).
    PipelineCache(Context& ctx, std::filesystem::path dir);
    ~PipelineCache();
    PipelineCache(const PipelineCache&) = delete;
    PipelineCache& operator=(const PipelineCache&) = delete;

    VkPipelineCache handle() const { return cache_; }
    const std::filesystem::path& file() const { return file_; }
    bool loadedFromDisk() const { return loaded_; }
    Status save();

private:
    Context& ctx_;
    VkPipelineCache cache_ = VK_NULL_HANDLE;
    std::filesystem::path file_;
    bool loaded_ = false;
    uint64_t loadedHash_ = 0;  // of the data read from file_, when loaded_
    size_t loadedSize_ = 0;
};

}  // namespace prism::vk
