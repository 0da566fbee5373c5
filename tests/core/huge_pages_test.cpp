// core/huge_pages.h: the copies are exact, and on Linux with transparent huge pages available the advice takes
// effect (the kernel reports huge pages inside the buffer's mapping).
#include <gtest/gtest.h>

#include <cstdint>
#include <fstream>
#include <sstream>
#include <string>

#include "core/huge_pages.h"

namespace prism::core {
namespace {

// AnonHugePages (kB) of the /proc/self/smaps mapping that contains p, or -1 if not found.
long hugeKbAt(const void* p) {
    std::ifstream smaps("/proc/self/smaps");
    const auto addr = reinterpret_cast<uintptr_t>(p);
    std::string line;
    bool inside = false;
    while (std::getline(smaps, line)) {
        uintptr_t lo = 0, hi = 0;
        char dash = 0;
        std::istringstream head(line);
        if (head >> std::hex >> lo >> dash >> hi && dash == '-') {
            inside = addr >= lo && addr < hi;
            continue;
        }
        if (inside && line.rfind("AnonHugePages:", 0) == 0) return std::stol(line.substr(14));
    }
    return -1;
}

TEST(HugePages, VectorAndCopyHoldTheirValues) {
    const auto v = hugePageVector<float>(3'000'000, 2.5f);
    ASSERT_EQ(v.size(), 3'000'000u);
    EXPECT_EQ(v.front(), 2.5f);
    EXPECT_EQ(v.back(), 2.5f);
    std::vector<float> src(2'500'000);
    for (size_t i = 0; i < src.size(); ++i) src[i] = float(i);
    const auto copy = hugePageCopy(std::span<const float>(src));
    EXPECT_EQ(copy, src);
    EXPECT_TRUE(hugePageVector<int>(0).empty());
    adviseHugePages(nullptr, 1 << 30);  // hints only: nothing happens
    adviseHugePages(src.data() + 1, 3);
}

TEST(HugePages, LargeBuffersGetHugePagesWhereTheKernelOffersThem) {
    std::ifstream mode("/sys/kernel/mm/transparent_hugepage/enabled");
    std::string modes;
    std::getline(mode, modes);
    if (modes.empty() || modes.find("[never]") != std::string::npos)
        GTEST_SKIP() << "transparent huge pages are off on this machine";
    const auto v = hugePageVector<uint8_t>(size_t(32) << 20, uint8_t(1));
    const long kb = hugeKbAt(v.data() + (8 << 20));  // inside the advised 2 MiB-aligned interior, its own mapping
    ASSERT_GE(kb, 0) << "no mapping found for the buffer";
    EXPECT_GT(kb, 0) << "THP mode '" << modes << "': the advised 32 MiB buffer has no huge pages";
}

}  // namespace
}  // namespace prism::core
