// VK_CHECK: Vulkan failures that the program cannot recover from (device lost, a broken call) abort with the
// file, line and the failing call. Recoverable failures (no device, bad files) use Result.
//
// Running out of memory for a resource is the exception, in both senses: an image the device cannot hold (an
// absurd --size; lavapipe has a 2 GiB heap) or a system out of RAM is the user's input, not a bug, so
// the allocator and the resource constructors throw OutOfMemory. It unwinds through the RAII wrappers (no
// Vulkan object leaks, every temporary file is removed) to the tool's main, which prints one line and exits 1.
#pragma once
#include <vulkan/vulkan.h>

#include <cstdint>
#include <stdexcept>
#include <string>

namespace prism::vk {

const char* resultString(VkResult result);
[[noreturn]] void vkFailed(VkResult result, const char* call, const char* file, int line);

class OutOfMemory : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

bool isOutOfMemory(VkResult result);
// "out of device memory for 'NAME' (SIZE)" (host memory likewise), NAME and SIZE left out where unknown.
[[noreturn]] void throwOutOfMemory(VkResult result, const char* name, uint64_t bytes);
// "1.07 GB", "64 MB", "12 KB".
std::string byteSize(uint64_t bytes);

}  // namespace prism::vk

// VK_CHECK, but an out-of-memory result throws OutOfMemory naming the resource (see above).
#define VK_CHECK_MEMORY(call, name, bytes)                                                           \
    do {                                                                                             \
        VkResult prism_vk_result_ = (call);                                                          \
        if (::prism::vk::isOutOfMemory(prism_vk_result_))                                            \
            ::prism::vk::throwOutOfMemory(prism_vk_result_, (name), (bytes));                        \
        if (prism_vk_result_ < 0) ::prism::vk::vkFailed(prism_vk_result_, #call, __FILE__, __LINE__); \
    } while (0)

#define VK_CHECK(call)                                                                 \
    do {                                                                               \
        VkResult prism_vk_result_ = (call);                                            \
        if (prism_vk_result_ < 0) ::prism::vk::vkFailed(prism_vk_result_, #call, __FILE__, __LINE__); \
    } while (0)
