#include "vk/memory.h"

#include <algorithm>
#include <bit>

#include "config.h"
#include "core/huge_pages.h"
#include "vk/check.h"
#include "vk/context.h"

namespace prism::vk {

MemoryAllocator::MemoryAllocator(Context& ctx) : ctx_(ctx) {
    vkGetPhysicalDeviceMemoryProperties(ctx.physicalDevice(), &props_);
    VkPhysicalDeviceVulkan11Properties v11{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_1_PROPERTIES};
    VkPhysicalDeviceProperties2 p{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_PROPERTIES_2, &v11};
    vkGetPhysicalDeviceProperties2(ctx.physicalDevice(), &p);
    VkDeviceSize heap = 0;
    for (uint32_t i = 0; i < props_.memoryHeapCount; ++i) heap = std::max(heap, props_.memoryHeaps[i].size);
    largestAllocation_ = std::min(heap, v11.maxMemoryAllocationSize ? v11.maxMemoryAllocationSize : heap);
}

void MemoryAllocator::checkFits(VkDeviceSize bytes, const char* name) const {
    if (bytes > largestAllocation_) throwOutOfMemory(VK_ERROR_OUT_OF_DEVICE_MEMORY, name, bytes);
}

MemoryAllocator::~MemoryAllocator() {
    for (auto& b : blocks_)
        if (b.memory) vkFreeMemory(ctx_.device(), b.memory, nullptr);
}

uint32_t MemoryAllocator::chooseType(uint32_t typeBits, MemoryUsage usage) const {
    VkMemoryPropertyFlags required = 0, preferred = 0;
    switch (usage) {
        case MemoryUsage::GpuOnly: preferred = VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT; break;
        case MemoryUsage::Upload: required = VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT; break;
        case MemoryUsage::Readback:
            required = VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT;
            preferred = VK_MEMORY_PROPERTY_HOST_CACHED_BIT;
            break;
    }
    int best = -1, bestScore = -1;
    for (uint32_t i = 0; i < props_.memoryTypeCount; ++i) {
        if (!(typeBits & (1u << i))) continue;
        const VkMemoryPropertyFlags f = props_.memoryTypes[i].propertyFlags;
        if ((f & required) != required) continue;
        // Prefer the wanted properties; for GPU-only memory avoid host-visible types (keep BAR space free).
        int score = std::popcount(f & preferred) * 4;
        if (usage == MemoryUsage::GpuOnly && !(f & VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT)) score += 1;
        if (score > bestScore) best = int(i), bestScore = score;
    }
    if (best < 0) throwOutOfMemory(VK_ERROR_OUT_OF_DEVICE_MEMORY, "no memory type fits", 0);
    return uint32_t(best);
}

VkDeviceMemory MemoryAllocator::allocateMemory(uint32_t type, VkDeviceSize size, void** mapped) {
    const VkDeviceSize heap = props_.memoryHeaps[props_.memoryTypes[type].heapIndex].size;
    if (size > std::min(heap, largestAllocation_)) throwOutOfMemory(VK_ERROR_OUT_OF_DEVICE_MEMORY, nullptr, size);
    VkMemoryAllocateInfo info{VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO};
    info.allocationSize = size;
    info.memoryTypeIndex = type;
    VkDeviceMemory memory;
    VK_CHECK_MEMORY(vkAllocateMemory(ctx_.device(), &info, nullptr, &memory), nullptr, size);
    *mapped = nullptr;
    if (props_.memoryTypes[type].propertyFlags & VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT) {
        VK_CHECK(vkMapMemory(ctx_.device(), memory, 0, VK_WHOLE_SIZE, 0, mapped));
        core::adviseHugePages(*mapped, size_t(size));  // lavapipe's device memory is host memory
    }
    return memory;
}

Allocation MemoryAllocator::allocate(const VkMemoryRequirements& req, MemoryUsage usage, ResourceKind kind,
                                     bool dedicated) {
    std::lock_guard lock(mutex_);
    Allocation a;
    a.memoryType = chooseType(req.memoryTypeBits, usage);
    a.size = req.size;
    if (dedicated || req.size >= config::kDedicatedThreshold) {
        a.memory = allocateMemory(a.memoryType, req.size, &a.mapped);
        a.block = -1;
        stats_.dedicatedBytes += req.size;
        stats_.dedicatedCount++;
    } else {
        for (size_t i = 0; i < blocks_.size() && !a.memory; ++i) {
            Block& b = blocks_[i];
            if (!b.memory || b.memoryType != a.memoryType || b.kind != kind) continue;
            if (auto offset = b.ranges->allocate(req.size, req.alignment)) {
                a.memory = b.memory, a.offset = *offset, a.block = int32_t(i);
                a.mapped = b.mapped ? static_cast<uint8_t*>(b.mapped) + *offset : nullptr;
            }
        }
        if (!a.memory) {
            Block b;
            b.memoryType = a.memoryType;
            b.kind = kind;
            b.memory = allocateMemory(a.memoryType, config::kMemoryBlockSize, &b.mapped);
            b.ranges = std::make_unique<RangeAllocator>(config::kMemoryBlockSize);
            const uint64_t offset = *b.ranges->allocate(req.size, req.alignment);
            // Reuse a freed slot so block indices held by live allocations stay valid.
            auto slot = std::find_if(blocks_.begin(), blocks_.end(), [](const Block& x) { return !x.memory; });
            if (slot == blocks_.end()) slot = blocks_.insert(slot, Block{});
            a.memory = b.memory, a.offset = offset, a.block = int32_t(slot - blocks_.begin());
            a.mapped = b.mapped ? static_cast<uint8_t*>(b.mapped) + offset : nullptr;
            *slot = std::move(b);
            stats_.blockBytes += config::kMemoryBlockSize;
            stats_.blockCount++;
        }
    }
    stats_.usedBytes += req.size;
    stats_.peakBytes = std::max(stats_.peakBytes, stats_.blockBytes + stats_.dedicatedBytes);
    return a;
}

void MemoryAllocator::free(Allocation& a) {
    if (!a.memory) return;
    std::lock_guard lock(mutex_);
    stats_.usedBytes -= a.size;
    if (a.block < 0) {
        vkFreeMemory(ctx_.device(), a.memory, nullptr);
        stats_.dedicatedBytes -= a.size;
        stats_.dedicatedCount--;
    } else {
        Block& b = blocks_[size_t(a.block)];
        b.ranges->free(a.offset, a.size);
        // Give an empty block back unless it is the last one of its type (avoids thrashing on reuse).
        const bool another = std::any_of(blocks_.begin(), blocks_.end(), [&](const Block& x) {
            return &x != &b && x.memory && x.memoryType == b.memoryType && x.kind == b.kind;
        });
        if (b.ranges->empty() && another) {
            vkFreeMemory(ctx_.device(), b.memory, nullptr);
            b = Block{};
            stats_.blockBytes -= config::kMemoryBlockSize;
            stats_.blockCount--;
        }
    }
    a = Allocation{};
}

MemoryStats MemoryAllocator::stats() const {
    std::lock_guard lock(mutex_);
    return stats_;
}

}  // namespace prism::vk
