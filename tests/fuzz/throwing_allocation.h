// Global operator new / delete for fuzz targets whose library sizes buffers from the input
// (OpenVDB reads a compressed block's size from the file and allocates it). Under
// AddressSanitizer, operator new reports an allocation it cannot satisfy as a fatal
// out-of-memory error even with allocator_may_return_null=1, so the fuzzer stops at the
// first such input and never reaches the reader's error handling. These replacements
// allocate with malloc (which ASan still intercepts and checks, and which returns null
// above max_allocation_size_mb under scripts/fuzz.sh's options) and throw std::bad_alloc
// on failure, as operator new does in a normal build: the input then fails the way it
// fails for a user. Include in exactly one translation unit of a target.
#pragma once

#include <cstdlib>
#include <new>

namespace ears::fuzz {

inline void* allocateOrThrow(std::size_t size, std::size_t alignment) {
    if (size == 0) size = 1;
    void* p = nullptr;
    if (alignment <= alignof(std::max_align_t)) {
        p = std::malloc(size);
    } else {
        // aligned_alloc needs a size that is a multiple of the alignment.
        const std::size_t rounded = (size + alignment - 1) / alignment * alignment;
        if (rounded >= size) p = std::aligned_alloc(alignment, rounded);
    }
    if (!p) throw std::bad_alloc();
    return p;
}

}  // namespace ears::fuzz

void* operator new(std::size_t size) { return ears::fuzz::allocateOrThrow(size, 0); }
void* operator new[](std::size_t size) { return ears::fuzz::allocateOrThrow(size, 0); }
void* operator new(std::size_t size, std::align_val_t a) {
    return ears::fuzz::allocateOrThrow(size, std::size_t(a));
}
void* operator new[](std::size_t size, std::align_val_t a) {
    return ears::fuzz::allocateOrThrow(size, std::size_t(a));
}
void* operator new(std::size_t size, const std::nothrow_t&) noexcept {
    try {
        return ears::fuzz::allocateOrThrow(size, 0);
    } catch (...) {
        return nullptr;
    }
}
void* operator new[](std::size_t size, const std::nothrow_t&) noexcept {
    try {
        return ears::fuzz::allocateOrThrow(size, 0);
    } catch (...) {
        return nullptr;
    }
}
void* operator new(std::size_t size, std::align_val_t a, const std::nothrow_t&) noexcept {
    try {
        return ears::fuzz::allocateOrThrow(size, std::size_t(a));
    } catch (...) {
        return nullptr;
    }
}
void* operator new[](std::size_t size, std::align_val_t a, const std::nothrow_t&) noexcept {
    try {
        return ears::fuzz::allocateOrThrow(size, std::size_t(a));
    } catch (...) {
        return nullptr;
    }
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t, const std::nothrow_t&) noexcept { std::free(p); }
