#include "core/image_header_check.h"

#include <filesystem>
#include <fstream>
#include <map>

#include "core/error.h"

namespace ears {

void checkImageSize(const std::string& path, int64_t width, int64_t height, int64_t maxPixels) {
    if (width <= 0 || height <= 0)
        throw InputError(path + ": image declares an empty size (" + std::to_string(width) + " x " +
                         std::to_string(height) + " pixels)");
    if (width > maxPixels / height)  // width * height > maxPixels, without overflow
        throw InputError(path + ": image declares " + std::to_string(width) + " x " +
                         std::to_string(height) + " pixels, more than the limit of " +
                         std::to_string(maxPixels) + " (a corrupt header?)");
}

namespace {

// OpenEXR allocates what a header declares before it reads it: an unknown attribute's value
// buffer from its size field, a preview image from its width and height, line-offset tables
// from the data window. The walk below follows the header layout of the OpenEXR file format
// (magic number, version flags, then per part a list of name, type name, int32 size and
// value, ended by an empty name; a multi-part file ends with an empty header).

// Value sizes of the attribute types OpenEXR reads field by field, ignoring the size field.
const std::map<std::string, int64_t>& fixedValueSizes() {
    static const std::map<std::string, int64_t> sizes = {{"box2i", 16},
                                                         {"box2f", 16},
                                                         {"chromaticities", 32},
                                                         {"compression", 1},
                                                         {"deepImageState", 1},
                                                         {"double", 8},
                                                         {"envmap", 1},
                                                         {"float", 4},
                                                         {"int", 4},
                                                         {"keycode", 28},
                                                         {"lineOrder", 1},
                                                         {"m33f", 36},
                                                         {"m33d", 72},
                                                         {"m44f", 64},
                                                         {"m44d", 128},
                                                         {"rational", 8},
                                                         {"tiledesc", 9},
                                                         {"timecode", 8},
                                                         {"v2i", 8},
                                                         {"v2f", 8},
                                                         {"v2d", 16},
                                                         {"v3i", 12},
                                                         {"v3f", 12},
                                                         {"v3d", 24}};
    return sizes;
}

class HeaderReader {
public:
    explicit HeaderReader(const std::string& path) : path_(path), in_(path, std::ios::binary) {
        std::error_code ec;
        size_ = int64_t(std::filesystem::file_size(path, ec));
        if (!in_ || ec) throw InputError(path + ": cannot open EXR file");
    }

    [[noreturn]] void fail(const std::string& what) const {
        throw InputError(path_ + ": not a valid EXR file (" + what + ")");
    }
    int64_t position() { return int64_t(in_.tellg()); }
    int64_t left() { return size_ - position(); }

    int32_t int32() {
        unsigned char b[4];
        if (!in_.read(reinterpret_cast<char*>(b), 4)) fail("truncated header");
        return int32_t(uint32_t(b[0]) | uint32_t(b[1]) << 8 | uint32_t(b[2]) << 16 |
                       uint32_t(b[3]) << 24);
    }
    // A null-terminated name of at most 255 characters (OpenEXR's limit).
    std::string name() {
        std::string s;
        for (char c; in_.get(c);) {
            if (c == '\0') return s;
            if (s.size() == 255) fail("a name longer than 255 characters");
            s += c;
        }
        fail("truncated header");
    }
    void skip(int64_t bytes) {
        if (bytes < 0 || bytes > left()) fail("truncated header");
        in_.seekg(bytes, std::ios::cur);
    }

private:
    std::string path_;
    std::ifstream in_;
    int64_t size_ = 0;
};

// Reads one attribute's value of `size` bytes (already checked to fit in the file) as
// OpenEXR will, and fails unless that reading ends exactly `size` bytes on.
void checkAttributeValue(HeaderReader& in, const std::string& name, const std::string& type,
                         int64_t size, int64_t maxPixels, const std::string& path) {
    const int64_t start = in.position();
    auto mismatch = [&](const std::string& what) {
        in.fail("attribute '" + name + "' of type " + type + " " + what);
    };
    const auto fixed = fixedValueSizes().find(type);
    if (fixed != fixedValueSizes().end()) {
        if (size != fixed->second)
            mismatch("declares " + std::to_string(size) + " bytes, not " +
                     std::to_string(fixed->second));
        if (name == "dataWindow" && type == "box2i") {
            const int64_t x0 = in.int32(), y0 = in.int32();
            const int64_t x1 = in.int32(), y1 = in.int32();
            checkImageSize(path, x1 - x0 + 1, y1 - y0 + 1, maxPixels);
        } else {
            in.skip(size);
        }
        return;
    }
    if (type == "chlist") {
        // Per channel: a name, then pixel type, linear flag, 3 reserved bytes and the two
        // sampling rates (16 bytes); an empty name ends the list.
        while (!in.name().empty()) {
            if (in.position() - start + 16 > size) mismatch("overruns its declared size");
            in.skip(16);
        }
    } else if (type == "preview") {
        const int64_t width = uint32_t(in.int32()), height = uint32_t(in.int32());
        // 4 * width * height == size - 8, tested without overflow (each is below 2^32).
        const bool consistent = size >= 8 && (width == 0 ? size == 8
                                                         : (size - 8) % (4 * width) == 0 &&
                                                               (size - 8) / (4 * width) == height);
        if (!consistent)
            mismatch("declares " + std::to_string(width) + " x " + std::to_string(height) +
                     " pixels in " + std::to_string(size) + " bytes");
        in.skip(size - 8);
    } else if (type == "stringvector") {
        while (in.position() - start < size) {
            const int64_t length = in.int32();
            if (length < 0 || length > size - (in.position() - start))
                mismatch("holds a string of " + std::to_string(length) + " bytes");
            in.skip(length);
        }
    } else if (type == "floatvector") {
        if (size % 4 != 0) mismatch("declares " + std::to_string(size) + " bytes");
        in.skip(size);
    } else {
        in.skip(size);  // string, idmanifest and types OpenEXR keeps opaque: read by size
    }
    if (in.position() - start != size)
        mismatch("holds " + std::to_string(in.position() - start) + " bytes where it declares " +
                 std::to_string(size));
}

}  // namespace

void checkExrHeaders(const std::string& path, int64_t maxPixels) {
    HeaderReader in(path);
    if (in.int32() != 20000630) in.fail("wrong magic number");
    const bool multipart = (in.int32() & 0x1000) != 0;
    for (int part = 0;; ++part) {
        bool emptyHeader = true;
        for (std::string name = in.name(); !name.empty(); name = in.name()) {
            emptyHeader = false;
            const std::string type = in.name();
            const int64_t size = in.int32();
            if (size < 0 || size > in.left())
                in.fail("attribute '" + name + "' declares " + std::to_string(size) +
                        " bytes where the file has " + std::to_string(in.left()) + " left");
            checkAttributeValue(in, name, type, size, maxPixels, path);
        }
        if (!multipart || emptyHeader) break;
        if (part > 1000) in.fail("more than 1000 parts");
    }
}

}  // namespace ears
