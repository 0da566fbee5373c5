// Device listing and choice, the validation net itself, memory sub-allocation, image round trips and timestamps.
#include <gtest/gtest.h>

#include <cstdlib>
#include <cstring>
#include <string>

#include "gpu_test.h"
#include "vk/check.h"
#include "vk/commands.h"
#include "vk/memory.h"
#include "vk/resources.h"
#include "vk/timing.h"

namespace prism::vk {
namespace {

using test::gpu;

TEST(Devices, ListsLavapipeAsSuitable) {
    auto devices = listDevices();
    ASSERT_TRUE(devices) << devices.error();
    ASSERT_FALSE(devices->empty());
    bool cpu = false;
    for (auto& d : *devices) {
        EXPECT_FALSE(d.name.empty());
        EXPECT_GE(d.apiVersion, VK_API_VERSION_1_3) << d.name;
        cpu |= d.type == VK_PHYSICAL_DEVICE_TYPE_CPU && d.suitable;
    }
    EXPECT_TRUE(cpu) << "expected lavapipe (a CPU device) among the devices";
}

TEST(Devices, ChoiceByIndexAndByName) {
    ContextOptions o;
    o.pipelineCache = false;
    o.device = "0";
    auto byIndex = Context::create(o);
    ASSERT_TRUE(byIndex) << byIndex.error();
    EXPECT_EQ((*byIndex)->deviceInfo().index, 0u);
    const std::string name = (*byIndex)->deviceInfo().name;
    byIndex->reset();

    o.device = name.substr(0, 4);  // a case-insensitive substring is enough
    for (char& c : o.device) c = char(std::toupper(uint8_t(c)));
    auto byName = Context::create(o);
    ASSERT_TRUE(byName) << byName.error();
    EXPECT_EQ((*byName)->deviceInfo().name, name);
}

TEST(Devices, UnknownDeviceIsAnErrorListingTheAvailableOnes) {
    ContextOptions o;
    o.pipelineCache = false;
    o.device = "no-such-gpu";
    auto ctx = Context::create(o);
    ASSERT_FALSE(ctx);
    EXPECT_NE(ctx.error().find("no Vulkan device matches 'no-such-gpu'"), std::string::npos) << ctx.error();
    EXPECT_NE(ctx.error().find("available: 0: "), std::string::npos) << ctx.error();
    o.device = "99";
    ctx = Context::create(o);
    ASSERT_FALSE(ctx);
}

// The net must catch a real validation error: an invalid vkCreateBuffer (usage 0) raises a message.
TEST(ValidationNet, CatchesAnInvalidCall) {
    test::ExpectValidationMessages expect;
    VkBufferCreateInfo info{VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO};
    info.size = 16;
    info.usage = 0;  // VUID-VkBufferCreateInfo-usage-requiredbitmask
    VkBuffer buffer = VK_NULL_HANDLE;
    vkCreateBuffer(gpu().device(), &info, nullptr, &buffer);
    if (buffer) vkDestroyBuffer(gpu().device(), buffer, nullptr);
    EXPECT_GE(expect.seen(), 1u);
}

// Run by CTest on its own (see CMakeLists.txt): outside an expectation scope the same call must FAIL the test.
TEST(ValidationNet, DISABLED_InvalidCallFailsTheTest) {
    VkBufferCreateInfo info{VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO};
    info.size = 16;
    VkBuffer buffer = VK_NULL_HANDLE;
    vkCreateBuffer(gpu().device(), &info, nullptr, &buffer);
    if (buffer) vkDestroyBuffer(gpu().device(), buffer, nullptr);
}

// The loader's notices are not validation messages: with VK_INSTANCE_LAYERS naming the validation layer as well
// (a developer's shell often has it), the loader says so for the instance and again for the device; the
// notice is printed once, and a test run in that shell must not fail for it.
TEST(ValidationNet, LoaderNoticesAreNotValidationMessages) {
    const char* old = std::getenv("VK_INSTANCE_LAYERS");
    const std::string saved = old ? old : "";
    setenv("VK_INSTANCE_LAYERS", "VK_LAYER_KHRONOS_validation", 1);
    const uint64_t before = validationMessageCount();
    testing::internal::CaptureStderr();
    {
        ContextOptions o;
        o.validation = true;
        auto ctx = Context::create(o);
        EXPECT_TRUE(ctx.ok()) << (ctx.ok() ? "" : ctx.error());
    }
    const std::string err = testing::internal::GetCapturedStderr();
    if (old) setenv("VK_INSTANCE_LAYERS", saved.c_str(), 1);
    else unsetenv("VK_INSTANCE_LAYERS");
    EXPECT_EQ(validationMessageCount(), before) << err;
    size_t notices = 0;
    for (size_t at = err.find("VK_INSTANCE_LAYERS"); at != std::string::npos; at = err.find("VK_INSTANCE_LAYERS", at + 1))
        ++notices;
    EXPECT_LE(notices, 1u) << err;
}

TEST(Memory, SubAllocatesSmallBuffersFromOneBlockAndFreesIt) {
    MemoryAllocator& mem = gpu().memory();
    const MemoryStats before = mem.stats();
    {
        std::vector<Buffer> buffers;
        for (int i = 0; i < 64; ++i)
            buffers.emplace_back(gpu(), BufferDesc{4096 + VkDeviceSize(i) * 16, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT,
                                                   MemoryUsage::GpuOnly, "small"});
        const MemoryStats during = mem.stats();
        EXPECT_LE(during.blockCount, before.blockCount + 1) << "64 small buffers should share one block";
        EXPECT_GE(during.usedBytes - before.usedBytes, 64u * 4096);
        Buffer big(gpu(), {64ull << 20, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, MemoryUsage::GpuOnly, "big"});
        EXPECT_EQ(mem.stats().dedicatedCount, before.dedicatedCount + 1);
    }
    EXPECT_EQ(mem.stats().usedBytes, before.usedBytes);
    EXPECT_EQ(mem.stats().dedicatedCount, before.dedicatedCount);
}

TEST(Memory, HostVisibleBuffersAreMappedAndRoundTrip) {
    Buffer b(gpu(), {1024, VK_BUFFER_USAGE_TRANSFER_SRC_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT, MemoryUsage::GpuOnly, "rt"});
    std::vector<uint8_t> data(1024);
    for (size_t i = 0; i < data.size(); ++i) data[i] = uint8_t(i * 7 + 3);
    uploadBuffer(gpu(), b, data);
    EXPECT_EQ(readbackBuffer(gpu(), b), data);
    Buffer up(gpu(), {256, VK_BUFFER_USAGE_TRANSFER_SRC_BIT, MemoryUsage::Upload, "upload"});
    EXPECT_NE(up.mapped(), nullptr);
}

// Every texel of every mip of every face gets a distinct value; upload, GPU copy into a second cube, download.
TEST(Images, CubeWithMipsRoundTripsThroughAGpuCopyWithTimestamps) {
    Context& ctx = gpu();
    ImageDesc desc{VK_FORMAT_R32_UINT, 16, 16, fullMipCount(16, 16), 6, true};
    desc.usage = VK_IMAGE_USAGE_TRANSFER_SRC_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT | VK_IMAGE_USAGE_SAMPLED_BIT;
    desc.name = "cube src";
    Image src(ctx, desc);
    desc.name = "cube dst";
    Image dst(ctx, desc);
    ASSERT_EQ(desc.mipLevels, 5u);

    std::vector<std::vector<uint8_t>> levels;
    for (uint32_t l = 0; l < desc.mipLevels; ++l) {
        const uint32_t n = src.width(l) * src.height(l) * 6;
        std::vector<uint32_t> texels(n);
        for (uint32_t i = 0; i < n; ++i) texels[i] = (l << 24) | i;
        levels.emplace_back(reinterpret_cast<uint8_t*>(texels.data()), reinterpret_cast<uint8_t*>(texels.data() + n));
    }
    uploadImage(ctx, src, levels, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, VK_PIPELINE_STAGE_2_COPY_BIT);

    GpuTimer timer(ctx);
    ASSERT_TRUE(timer.supported()) << "lavapipe supports timestamps";
    ctx.submitAndWait([&](VkCommandBuffer cmd) {
        timer.reset(cmd);
        imageBarrier(cmd, dst, {VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, VK_PIPELINE_STAGE_2_NONE,
                                VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_NONE, VK_ACCESS_2_TRANSFER_WRITE_BIT});
        timer.begin(cmd, "copy");
        std::vector<VkImageCopy> regions;
        for (uint32_t l = 0; l < desc.mipLevels; ++l)
            regions.push_back({{VK_IMAGE_ASPECT_COLOR_BIT, l, 0, 6}, {}, {VK_IMAGE_ASPECT_COLOR_BIT, l, 0, 6}, {},
                               {src.width(l), src.height(l), 1}});
        for (int repeat = 0; repeat < 20; ++repeat)  // enough work for a measurable, non-zero time
            vkCmdCopyImage(cmd, src.handle(), VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, dst.handle(),
                           VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, uint32_t(regions.size()), regions.data());
        timer.end(cmd);
        imageBarrier(cmd, dst, {VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL,
                                VK_PIPELINE_STAGE_2_COPY_BIT, VK_PIPELINE_STAGE_2_COPY_BIT,
                                VK_ACCESS_2_TRANSFER_WRITE_BIT, VK_ACCESS_2_TRANSFER_READ_BIT});
    });
    for (uint32_t l = 0; l < desc.mipLevels; ++l)
        EXPECT_EQ(readbackImage(ctx, dst, l, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL), levels[l]) << "level " << l;

    auto times = timer.results();
    ASSERT_EQ(times.size(), 1u);
    EXPECT_EQ(times[0].name, "copy");
    EXPECT_GT(times[0].ms, 0.0);
    EXPECT_LT(times[0].ms, 5000.0);
}

}  // namespace
}  // namespace prism::vk
