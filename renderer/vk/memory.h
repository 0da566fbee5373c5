// MemoryAllocator: sub-allocates buffers and images out of large VkDeviceMemory blocks (VMA is not packaged;
// this is the small subset Prism needs). Blocks are kept per memory type and per resource kind (linear buffers
// vs optimal-tiling images live in separate blocks, so bufferImageGranularity never matters). Host-visible
// blocks stay mapped. Large resources get a dedicated allocation.
#pragma once
#include <vulkan/vulkan.h>

#include <cstdint>
#include <memory>
#include <mutex>
#include <vector>

#include "vk/range_allocator.h"

namespace prism::vk {

class Context;

enum class MemoryUsage {
    GpuOnly,   // device-local; uploads go through a staging buffer
    Upload,    // host-visible + coherent, written by the CPU (staging, uniforms)
    Readback,  // host-visible + coherent, preferably cached, read by the CPU
    // Host memory is always coherent: no flush/invalidate bookkeeping (every desktop driver offers it).
};

enum class ResourceKind { Linear, Optimal };

// Every host-visible block the allocator maps is advised to use transparent huge pages (core/huge_pages.h): on
// lavapipe, whose device memory is host memory, touching 84 MB of new 4 KiB pages measured 440 ms against 14 ms
// with huge pages on this machine class.

struct Allocation {
    VkDeviceMemory memory = VK_NULL_HANDLE;
    VkDeviceSize offset = 0, size = 0;
    void* mapped = nullptr;  // host pointer at `offset`, or null when not host-visible
    uint32_t memoryType = 0;
    int32_t block = -1;  // index of the pooled block, or -1 for a dedicated allocation
    explicit operator bool() const { return memory != VK_NULL_HANDLE; }
};

struct MemoryStats {
    uint64_t blockBytes = 0;      // VkDeviceMemory held in pooled blocks
    uint64_t dedicatedBytes = 0;  // VkDeviceMemory held in dedicated allocations
    uint64_t usedBytes = 0;       // bytes handed out (pooled + dedicated)
    uint64_t peakBytes = 0;       // high-water mark of blockBytes + dedicatedBytes
    uint32_t blockCount = 0, dedicatedCount = 0;
};

class MemoryAllocator {
public:
    explicit MemoryAllocator(Context& ctx);
    ~MemoryAllocator();
    MemoryAllocator(const MemoryAllocator&) = delete;
    MemoryAllocator& operator=(const MemoryAllocator&) = delete;

    Allocation allocate(const VkMemoryRequirements& req, MemoryUsage usage, ResourceKind kind, bool dedicated = false);
    // Throws OutOfMemory (vk/check.h) naming `name` when no single allocation of `bytes` can exist on this device
    // (past maxMemoryAllocationSize or the largest heap), before Vulkan is asked: asking is a validation error.
    void checkFits(VkDeviceSize bytes, const char* name) const;
    void free(Allocation& allocation);
    MemoryStats stats() const;

private:
    struct Block {
        VkDeviceMemory memory = VK_NULL_HANDLE;
        uint32_t memoryType = 0;
        ResourceKind kind = ResourceKind::Linear;
        void* mapped = nullptr;
        std::unique_ptr<RangeAllocator> ranges;
    };
    uint32_t chooseType(uint32_t typeBits, MemoryUsage usage) const;
    VkDeviceMemory allocateMemory(uint32_t type, VkDeviceSize size, void** mapped);

    Context& ctx_;
    VkPhysicalDeviceMemoryProperties props_{};
    VkDeviceSize largestAllocation_ = 0;  // min(maxMemoryAllocationSize, the largest heap)
    mutable std::mutex mutex_;
    std::vector<Block> blocks_;
    MemoryStats stats_;
};

}  // namespace prism::vk
