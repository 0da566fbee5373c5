#include "vk/check.h"

#include <cstdio>
#include <cstdlib>
#include <string>

namespace prism::vk {

const char* resultString(VkResult r) {
    switch (r) {
#define PRISM_CASE(x) case x: return #x;
        PRISM_CASE(VK_SUCCESS) PRISM_CASE(VK_NOT_READY) PRISM_CASE(VK_TIMEOUT) PRISM_CASE(VK_EVENT_SET)
        PRISM_CASE(VK_EVENT_RESET) PRISM_CASE(VK_INCOMPLETE) PRISM_CASE(VK_ERROR_OUT_OF_HOST_MEMORY)
        PRISM_CASE(VK_ERROR_OUT_OF_DEVICE_MEMORY) PRISM_CASE(VK_ERROR_INITIALIZATION_FAILED)
        PRISM_CASE(VK_ERROR_DEVICE_LOST) PRISM_CASE(VK_ERROR_MEMORY_MAP_FAILED) PRISM_CASE(VK_ERROR_LAYER_NOT_PRESENT)
        PRISM_CASE(VK_ERROR_EXTENSION_NOT_PRESENT) PRISM_CASE(VK_ERROR_FEATURE_NOT_PRESENT)
        PRISM_CASE(VK_ERROR_INCOMPATIBLE_DRIVER) PRISM_CASE(VK_ERROR_TOO_MANY_OBJECTS)
        PRISM_CASE(VK_ERROR_FORMAT_NOT_SUPPORTED) PRISM_CASE(VK_ERROR_FRAGMENTED_POOL) PRISM_CASE(VK_ERROR_UNKNOWN)
        PRISM_CASE(VK_ERROR_OUT_OF_POOL_MEMORY) PRISM_CASE(VK_ERROR_INVALID_EXTERNAL_HANDLE)
        PRISM_CASE(VK_ERROR_FRAGMENTATION) PRISM_CASE(VK_ERROR_SURFACE_LOST_KHR)
        PRISM_CASE(VK_ERROR_NATIVE_WINDOW_IN_USE_KHR) PRISM_CASE(VK_SUBOPTIMAL_KHR) PRISM_CASE(VK_ERROR_OUT_OF_DATE_KHR)
        PRISM_CASE(VK_PIPELINE_COMPILE_REQUIRED)
#undef PRISM_CASE
        default: return "VK_RESULT_UNKNOWN";
    }
}

bool isOutOfMemory(VkResult result) {
    return result == VK_ERROR_OUT_OF_DEVICE_MEMORY || result == VK_ERROR_OUT_OF_HOST_MEMORY;
}

std::string byteSize(uint64_t bytes) {
    char text[32];
    if (bytes >= 1000000000ull) std::snprintf(text, sizeof text, "%.2f GB", double(bytes) / 1e9);
    else if (bytes >= 1000000ull) std::snprintf(text, sizeof text, "%.0f MB", double(bytes) / 1e6);
    else std::snprintf(text, sizeof text, "%.0f KB", double(bytes) / 1e3);
    return text;
}

void throwOutOfMemory(VkResult result, const char* name, uint64_t bytes) {
    std::string what = result == VK_ERROR_OUT_OF_HOST_MEMORY ? "out of host memory" : "out of device memory";
    if (name && *name) what += std::string(" for '") + name + "'";
    if (bytes) what += " (" + byteSize(bytes) + ")";
    throw OutOfMemory(what);
}

void vkFailed(VkResult result, const char* call, const char* file, int line) {
    std::fprintf(stderr, "%s:%d: fatal Vulkan error %s (%d) from %s\n", file, line, resultString(result),
                 int(result), call);
    std::fflush(stderr);
    std::abort();
}

}  // namespace prism::vk
