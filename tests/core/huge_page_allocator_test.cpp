// The allocator behind the statistics cache's large per-ray arrays: small and large
// vectors hold and keep their values, are aligned as their type asks, and large ones
// start on a huge-page boundary.
#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

#include "core/huge_page_allocator.h"

namespace ears {
namespace {

struct alignas(64) Line {
    double values[8];
};

template <class T>
uintptr_t address(const T* p) {
    return reinterpret_cast<uintptr_t>(p);
}

TEST(HugePageAllocator, SmallAndLargeVectorsKeepTheirValues) {
    std::vector<Line, HugePageAllocator<Line>> small(10);
    EXPECT_EQ(address(small.data()) % alignof(Line), 0u);
    const size_t largeCount = (size_t(5) << 20) / sizeof(Line);  // 5 MiB
    std::vector<Line, HugePageAllocator<Line>> large(largeCount);
    EXPECT_EQ(address(large.data()) % kHugePageBytes, 0u);
    // Value-initialised like any vector, writable throughout, and kept when it grows.
    EXPECT_EQ(large.front().values[0], 0.0);
    EXPECT_EQ(large.back().values[7], 0.0);
    for (size_t i = 0; i < large.size(); ++i) large[i].values[i % 8] = double(i);
    large.resize(largeCount * 2);
    EXPECT_EQ(address(large.data()) % kHugePageBytes, 0u);
    for (size_t i = 0; i < largeCount; i += 997) EXPECT_EQ(large[i].values[i % 8], double(i));
    EXPECT_EQ(large[largeCount + 1].values[0], 0.0);
    // Shrinking to a small capacity moves to the ordinary heap and back.
    large.resize(3);
    large.shrink_to_fit();
    EXPECT_EQ(large[2].values[2], 2.0);
    EXPECT_EQ(address(large.data()) % alignof(Line), 0u);
}

}  // namespace
}  // namespace ears
