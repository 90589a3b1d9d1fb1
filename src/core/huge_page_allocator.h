// A std::allocator for large arrays read at random on the per-ray path (the statistics
// cache's decision table and splat bins). With 4 KiB pages such an array of a few MiB
// spans more pages than the TLB holds, so almost every access also walks the page table;
// allocations of 2 MiB and more are therefore aligned to 2 MiB and advised as
// transparent huge pages (Linux madvise; a no-op elsewhere or when THP is off).
// Smaller allocations use the ordinary heap.
#pragma once

#include <cstddef>
#include <cstdlib>
#include <new>

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace ears {

inline constexpr size_t kHugePageBytes = size_t(2) << 20;

template <class T>
struct HugePageAllocator {
    using value_type = T;

    HugePageAllocator() noexcept = default;
    template <class U>
    HugePageAllocator(const HugePageAllocator<U>&) noexcept {}

    T* allocate(size_t n) {
        const size_t bytes = n * sizeof(T);
        if (bytes < kHugePageBytes) return static_cast<T*>(::operator new(bytes, alignment()));
        const size_t rounded = (bytes + kHugePageBytes - 1) / kHugePageBytes * kHugePageBytes;
        void* p = std::aligned_alloc(kHugePageBytes, rounded);
        if (!p) throw std::bad_alloc();
#if defined(__linux__) && defined(MADV_HUGEPAGE)
        madvise(p, rounded, MADV_HUGEPAGE);  // advisory: failure just keeps small pages
#endif
        return static_cast<T*>(p);
    }

    void deallocate(T* p, size_t n) noexcept {
        if (n * sizeof(T) < kHugePageBytes)
            ::operator delete(p, alignment());
        else
            std::free(p);
    }

    template <class U>
    bool operator==(const HugePageAllocator<U>&) const noexcept {
        return true;
    }

private:
    static std::align_val_t alignment() {
        return std::align_val_t(alignof(T) > alignof(std::max_align_t) ? alignof(T)
                                                                       : alignof(std::max_align_t));
    }
};

}  // namespace ears
