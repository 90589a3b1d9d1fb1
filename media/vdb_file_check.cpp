#include "media/vdb_file_check.h"

#include <openvdb/Metadata.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cctype>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <utility>
#include <vector>

#include "core/error.h"

namespace ears {

namespace {

// OpenVDB's compression flags (io/Compression.h) and the per-node metadata byte that
// says which inactive values and selection mask precede a node's values.
constexpr uint32_t kCompressZip = 0x1, kCompressActiveMask = 0x2, kCompressBlosc = 0x4;
constexpr int kNoMaskAndOneInactiveValue = 2, kMaskAndNoInactiveValues = 3,
              kMaskAndOneInactiveValue = 4, kMaskAndTwoInactiveValues = 5, kNoMaskAndAllValues = 6;
constexpr uint32_t kFirstNodeMaskCompressionVersion = 222;
constexpr uint64_t kFloatBytes = 4, kHalfBytes = 2;

// Bytes that each transform map type of OpenVDB's current format writes (math/Maps.h), or
// 0 for one not listed (the frustum map, which the loader does not support).
uint64_t mapBytes(const std::string& mapType) {
    constexpr uint64_t kVec3d = 24;
    if (mapType == "AffineMap" || mapType == "UnitaryMap") return 16 * 8;  // a Mat4d
    if (mapType == "ScaleMap" || mapType == "UniformScaleMap") return 5 * kVec3d;
    if (mapType == "TranslationMap") return kVec3d;
    if (mapType == "ScaleTranslateMap" || mapType == "UniformScaleTranslateMap") return 6 * kVec3d;
    return 0;
}

// A grid's name as OpenVDB looks it up: the unique name without its "\x1e<index>" suffix.
std::string strippedGridName(const std::string& uniqueName) {
    return uniqueName.substr(0, uniqueName.find('\x1e'));
}

// Set bits of a node mask as OpenVDB stores it (64-bit words, bit i of word i / 64).
uint64_t countOn(const std::vector<uint8_t>& mask) {
    uint64_t n = 0;
    for (uint8_t byte : mask) n += uint64_t(std::popcount(byte));
    return n;
}

bool isOn(const std::vector<uint8_t>& mask, size_t bit) { return (mask[bit / 8] >> (bit % 8)) & 1; }

// One grid descriptor, with whether the check walked its tree.
struct Descriptor {
    std::string uniqueName;  // "name" or "name\x1e<index>" for a repeated name
    std::string type;
    std::string instanceParent;
    bool checked = false;  // its tree (or, for an instance, its header) was walked
    bool isFloat() const {
        return type == "Tree_float_5_4_3" || type == "Tree_float_5_4_3_HalfFloat";
    }
};

// OpenVDB's spelling of a repeated name for users ("name[2]") and back (GridDescriptor's
// nameAsString and stringAsUniqueName).
std::string nameAsString(const std::string& uniqueName) {
    const size_t at = uniqueName.find('\x1e');
    if (at == std::string::npos) return uniqueName;
    return uniqueName.substr(0, at) + "[" + uniqueName.substr(at + 1) + "]";
}
std::string stringAsUniqueName(const std::string& name) {
    if (name.empty() || name.back() != ']') return name;
    const size_t open = name.rfind('[');
    if (open == std::string::npos || open + 2 > name.size() - 1) return name;
    for (size_t i = open + 1; i + 1 < name.size(); ++i)
        if (!std::isdigit(static_cast<unsigned char>(name[i]))) return name;
    return name.substr(0, open) + '\x1e' + name.substr(open + 1, name.size() - open - 2);
}

// The descriptor OpenVDB's File::findDescriptor picks for `name`: the first grid of that
// name or, for "name[N]", the grid whose unique name is "name\x1eN". Null for none.
const Descriptor* findDescriptor(const std::vector<Descriptor>& grids, const std::string& name) {
    const std::string unique = stringAsUniqueName(name);
    std::string key = name;
    const auto named = [&](const Descriptor& d) { return strippedGridName(d.uniqueName) == key; };
    if (std::none_of(grids.begin(), grids.end(), named)) key = strippedGridName(unique);
    for (const Descriptor& d : grids) {
        if (!named(d)) continue;
        if (name == unique || d.uniqueName == unique || d.uniqueName == name) return &d;
    }
    return nullptr;
}

class VdbFileCheck {
public:
    VdbFileCheck(const std::string& path, uint64_t size)
        : path_(path),
          size_(size),
          bufferBytes_(std::clamp<uint64_t>(size, 4096, 1 << 20)),
          buffer_(new char[bufferBytes_]),
          end_(size) {
        // A large buffer (but no larger than the file), and small skips read through it
        // rather than seeking: a file holds a few skips per leaf, and each seek would refill
        // the buffer with a system call.
        in_.rdbuf()->pubsetbuf(buffer_.get(), std::streamsize(bufferBytes_));
        in_.open(path, std::ios::binary);
    }

    bool opened() const { return bool(in_); }

    void run(const std::string& gridName) {
        header();
        skipMetadata("the file metadata");
        const uint32_t gridCount = readU32("the grid count");
        std::vector<Descriptor> grids;
        for (uint32_t i = 0; i < gridCount; ++i) {
            Descriptor d;
            d.uniqueName = readString("a grid descriptor");
            d.type = readString("a grid descriptor");
            d.instanceParent = readString("a grid descriptor");
            const int64_t gridPos = readI64("a grid descriptor");
            const int64_t blockPos = readI64("a grid descriptor");
            const int64_t endPos = readI64("a grid descriptor");
            const std::string& name = d.uniqueName;
            // An instance has no blocks of its own (OpenVDB writes a block position of 0).
            const bool blocksInRange = blockPos >= gridPos && endPos >= blockPos;
            if (gridPos < int64_t(pos_) || endPos < gridPos ||
                (d.instanceParent.empty() && !blocksInRange))
                fail("grid '" + name + "' has inconsistent offsets");
            if (uint64_t(endPos) > size_)
                fail("grid '" + name + "' ends at byte " + std::to_string(endPos));
            const uint64_t next = uint64_t(endPos);
            // Every float grid: the one asked for may be an instance of any other.
            if (d.isFloat()) {
                grid_ = name;
                end_ = next;
                seek(uint64_t(gridPos));
                d.checked = floatGrid(d.type != "Tree_float_5_4_3", d.instanceParent.empty());
                grid_.clear();
                end_ = size_;
            }
            seek(next);
            grids.push_back(std::move(d));
        }
        // The grids OpenVDB will read: the one asked for and, for an instance, its parent.
        const Descriptor* requested = findDescriptor(grids, gridName);
        if (!requested) return;  // no such grid: the loader lists the grids there are
        requireReadable(*requested, gridName, "");
        if (!requested->instanceParent.empty()) {
            const Descriptor* parent =
                findDescriptor(grids, nameAsString(requested->instanceParent));
            if (!parent)
                throw InputError(path_ + ": OpenVDB grid '" + gridName +
                                 "' is an instance of a grid the file does not have");
            requireReadable(*parent, nameAsString(requested->instanceParent),
                            " (the instance parent of '" + gridName + "')");
        }
    }

private:
    // A grid OpenVDB will read must be a float grid whose tree the check walked.
    void requireReadable(const Descriptor& d, const std::string& name,
                         const std::string& role) const {
        if (!d.isFloat())
            throw InputError(path_ + ": OpenVDB grid '" + name + "'" + role + " has type " +
                             d.type + ", expected a float grid (Tree_float_5_4_3)");
        if (!d.checked)
            throw InputError(path_ + ": OpenVDB grid '" + name + "'" + role +
                             " has a transform other than an affine map (e.g. a frustum), "
                             "which is not supported");
    }

    [[noreturn]] void fail(const std::string& what) const {
        throw InputError(path_ + ": not a valid OpenVDB file (" + what + " at byte " +
                         std::to_string(pos_) + " of " + std::to_string(size_) +
                         "; truncated or corrupt?)");
    }

    // Reads are bounded by the file, or while a grid is walked by that grid's end.
    void ensure(uint64_t n, const std::string& what) const {
        if (n > end_ - pos_)
            fail((grid_.empty() ? std::string("the file") : "grid '" + grid_ + "'") +
                 " ends inside " + what);
    }
    void read(void* dst, uint64_t n, const std::string& what) {
        ensure(n, what);
        in_.read(static_cast<char*>(dst), std::streamsize(n));
        if (!in_) fail("cannot read " + what);
        pos_ += n;
    }
    void skip(uint64_t n, const std::string& what) {
        ensure(n, what);
        if (n > bufferBytes_ / 2) return seek(pos_ + n);
        in_.ignore(std::streamsize(n));
        if (!in_) fail("cannot read " + what);
        pos_ += n;
    }
    void seek(uint64_t to) {
        pos_ = to;
        in_.seekg(std::streamoff(pos_));
    }
    uint32_t readU32(const std::string& what) {
        uint32_t v = 0;
        read(&v, 4, what);
        return v;
    }
    int64_t readI64(const std::string& what) {
        int64_t v = 0;
        read(&v, 8, what);
        return v;
    }
    std::string readString(const std::string& what) {
        const uint32_t n = readU32(what);
        ensure(n, what);
        std::string s(n, '\0');
        read(s.data(), n, what);
        return s;
    }
    std::vector<uint8_t> readBytes(uint64_t n, const std::string& what) {
        ensure(n, what);
        std::vector<uint8_t> bytes(n);
        read(bytes.data(), n, what);
        return bytes;
    }

    // The magic number, the version, the library version, the offsets flag, the
    // compression flag of versions 220-221 and the UUID.
    void header() {
        int64_t magic = 0;
        read(&magic, 8, "the header");
        if (magic != int64_t(0x56444220)) fail("no OpenVDB magic number");
        version_ = readU32("the header");
        if (version_ < 220)
            fail("format version " + std::to_string(version_) +
                 ", older than 220 (OpenVDB 1.x); re-save the file with a current OpenVDB");
        skip(8, "the header");  // library major and minor version
        char hasOffsets = 0;
        read(&hasOffsets, 1, "the header");
        if (!hasOffsets)
            fail(
                "a file written as a stream, without grid offsets; re-save it with "
                "openvdb::io::File");
        // Before version 222 one flag for the whole file says whether data is zipped; from
        // 222 on each grid carries its flags.
        fileCompression_ = kCompressZip | kCompressActiveMask;
        if (version_ < kFirstNodeMaskCompressionVersion) {
            char zipped = 0;
            read(&zipped, 1, "the header");
            fileCompression_ = zipped ? kCompressZip : 0;
        }
        // The UUID, read as OpenVDB reads it (boost's operator>>): 16 hex byte pairs with
        // dashes after the 4th, 6th, 8th and 10th, each character after optional
        // whitespace. A malformed one fails OpenVDB's stream, which then reads
        // uninitialised counts.
        const auto readUuidChar = [&] {
            char c = ' ';
            while (std::isspace(static_cast<unsigned char>(c))) read(&c, 1, "the file's UUID");
            return c;
        };
        for (int byte = 0; byte < 16; ++byte) {
            for (int digit = 0; digit < 2; ++digit)
                if (!std::isxdigit(static_cast<unsigned char>(readUuidChar())))
                    fail("a malformed file UUID");
            if ((byte == 3 || byte == 5 || byte == 7 || byte == 9) && readUuidChar() != '-')
                fail("a malformed file UUID");
        }
    }

    // A metadata map as OpenVDB reads it (MetaMap::readMeta): a value of a registered type
    // other than string is read as that type's size whatever its size field says, so the
    // field must hold that size, else OpenVDB's reading position and ours part (a fuzz
    // finding: OpenVDB then took an int64 value for a string length of 1.7 GB).
    void skipMetadata(const std::string& what) {
        const uint32_t count = readU32(what);
        for (uint32_t i = 0; i < count; ++i) {
            readString(what);
            const std::string type = readString(what);
            const uint32_t bytes = readU32(what);
            if (type == "__delayedload") {
                if (bytes > 0) skipDelayedLoadValue(bytes);
                continue;
            }
            if (type != "string" && openvdb::Metadata::isRegisteredType(type)) {
                const uint32_t expected = openvdb::Metadata::createMetadata(type)->size();
                if (bytes != expected)
                    fail(what + " of type " + type + " declaring " + std::to_string(bytes) +
                         " bytes instead of " + std::to_string(expected));
            }
            skip(bytes, what);
        }
    }

    // The 16-byte header of a Blosc block of `stored` bytes: its uncompressed size (bytes
    // 4-7) must be `uncompressed` and its compressed size (bytes 12-15, header included)
    // `stored`, since Blosc decompresses by these fields alone. With `padded`, a block of
    // fewer than 128 bytes may hold them padded to 128 (OpenVDB's points::bloscCompress,
    // which the delayed-load metadata uses, pads so that Blosc compresses at all).
    void skipBloscBlock(uint64_t stored, uint64_t uncompressed, const std::string& what,
                        bool padded = false) {
        constexpr uint64_t kPadBytes = 128;  // points/StreamCompression.h, BLOSC_PAD_BYTES
        uint8_t header[16];
        if (stored < sizeof header) fail(what + " with a truncated Blosc block");
        read(header, sizeof header, what);
        const auto field = [&](int at) {
            uint32_t v = 0;
            std::memcpy(&v, header + at, 4);
            return v;
        };
        const bool sizeAgrees = field(4) == uncompressed ||
                                (padded && uncompressed < kPadBytes && field(4) == kPadBytes);
        if (!sizeAgrees || field(12) != stored)
            fail(what + " with a Blosc block whose sizes disagree");
        skip(stored - sizeof header, what);
    }

    // The value of OpenVDB's delayed-load metadata (io::DelayedLoadMetadata, written with
    // every grid), `bytes` long: a leaf count, then a mask of a byte per leaf and optionally
    // a size of 8 bytes per leaf, each either raw or Blosc-compressed behind a size field.
    // OpenVDB allocates what these fields say and reads on past `bytes` if they overrun it.
    void skipDelayedLoadValue(uint32_t bytes) {
        const std::string what = "the delayed-load metadata";
        const uint64_t end = pos_ + bytes;
        const uint64_t leaves = readU32(what);
        if (leaves > size_) fail(what + " declaring more leaves than the file has bytes");
        const auto skipArray = [&](uint32_t stored, uint64_t elementBytes) {
            if (stored == 0) return skip(leaves * elementBytes, what);
            skipBloscBlock(stored, leaves * elementBytes, what, /*padded=*/true);
        };
        skipArray(readU32(what), 1);
        const uint32_t sizes = readU32(what);
        if (sizes != std::numeric_limits<uint32_t>::max()) skipArray(sizes, 8);
        if (pos_ > end) fail(what + " longer than its declared size");
        skip(end - pos_, what);
    }

    // One float grid from its descriptor's grid position: compression flags, metadata,
    // transform and, unless it is an instance, its tree. False when its transform is not
    // one the check can skip (a frustum map): its tree is not walked, and the grid may not
    // be read.
    bool floatGrid(bool half, bool hasTree) {
        compression_ = fileCompression_;
        if (version_ >= kFirstNodeMaskCompressionVersion)
            compression_ = readU32("a grid's compression flags");
        half_ = half;
        skipMetadata("a grid's metadata");
        const std::string map = readString("a grid transform");
        const uint64_t transform = mapBytes(map);
        if (transform == 0) return false;
        skip(transform, "a grid transform");
        if (hasTree) tree();
        return true;
    }

    // The tree: its topology (root, two levels of internal nodes, leaf masks), then the
    // leaves' buffers, in the order OpenVDB reads them.
    void tree() {
        skip(4, "a grid's buffer count");
        skip(kFloatBytes, "a grid's background value");
        const uint32_t tiles = readU32("a grid's root counts");
        const uint32_t children = readU32("a grid's root counts");
        // The root's table, keyed by origin as OpenVDB's is: a later entry replaces an
        // earlier one of the same origin, and buffers are read in the table's order.
        std::map<std::array<int32_t, 3>, std::optional<std::pair<size_t, size_t>>> table;
        std::array<int32_t, 3> origin{};
        for (uint32_t t = 0; t < tiles; ++t) {
            read(origin.data(), 12, "a root tile");
            skip(kFloatBytes + 1, "a root tile");  // value and active flag
            table[origin] = std::nullopt;
        }
        leafMasks_.clear();
        for (uint32_t c = 0; c < children; ++c) {
            read(origin.data(), 12, "a root child");
            const size_t first = leafMasks_.size();
            internalTopology(5);
            table[origin] = std::make_pair(first, leafMasks_.size());
        }
        for (const auto& [key, leaves] : table) {
            if (!leaves) continue;
            for (size_t l = leaves->first; l < leaves->second; ++l) leafBuffers(leafMasks_[l]);
        }
    }

    // An internal node of 2^(3 log2Dim) entries: child mask, value mask, its tile values,
    // then its children (internal nodes of log2Dim 4, or leaves) in mask order.
    void internalTopology(int log2Dim) {
        const uint64_t entries = uint64_t(1) << (3 * log2Dim);
        const std::vector<uint8_t> childMask = readBytes(entries / 8, "an internal node's masks");
        const std::vector<uint8_t> valueMask = readBytes(entries / 8, "an internal node's masks");
        const uint64_t values =
            version_ >= kFirstNodeMaskCompressionVersion ? entries : entries - countOn(childMask);
        compressedValues(values, countOn(valueMask), entries / 8);
        for (size_t i = 0; i < entries; ++i) {
            if (!isOn(childMask, i)) continue;
            if (log2Dim == 5)
                internalTopology(4);
            else
                leafMasks_.push_back(readBytes(64, "a leaf's value mask"));
        }
    }

    // One leaf's buffer: its value mask again (which must equal the topology's: OpenVDB
    // uses one or the other depending on the stream), then its 512 values.
    void leafBuffers(const std::vector<uint8_t>& topologyMask) {
        if (readBytes(64, "a leaf's value mask") != topologyMask)
            fail("grid '" + grid_ + "' has a leaf whose two value masks differ");
        int8_t buffers = 1;
        if (version_ < kFirstNodeMaskCompressionVersion) {
            skip(12, "a leaf's origin");
            read(&buffers, 1, "a leaf's buffer count");
        }
        compressedValues(512, countOn(topologyMask), 64);
        // Auxiliary buffers of old files: plain values, zipped or not.
        const uint32_t zipped = compression_ & kCompressZip;
        for (int b = 1; b < buffers; ++b) data(512, zipped);
    }

    // io::readCompressedValues: the metadata byte, up to two inactive values and a
    // selection mask of `maskBytes`, then `destCount` values, or only the active ones
    // (`activeCount`) when the grid is mask-compressed.
    void compressedValues(uint64_t destCount, uint64_t activeCount, uint64_t maskBytes) {
        int8_t metadata = kNoMaskAndAllValues;
        if (version_ >= kFirstNodeMaskCompressionVersion)
            read(&metadata, 1, "a node's compression metadata");
        if (metadata == kNoMaskAndOneInactiveValue || metadata == kMaskAndOneInactiveValue ||
            metadata == kMaskAndTwoInactiveValues) {
            skip(kFloatBytes, "a node's inactive value");
            if (metadata == kMaskAndTwoInactiveValues) skip(kFloatBytes, "a node's inactive value");
        }
        if (metadata == kMaskAndNoInactiveValues || metadata == kMaskAndOneInactiveValue ||
            metadata == kMaskAndTwoInactiveValues)
            skip(maskBytes, "a node's selection mask");
        uint64_t count = destCount;
        if ((compression_ & kCompressActiveMask) && metadata != kNoMaskAndAllValues &&
            version_ >= kFirstNodeMaskCompressionVersion)
            count = activeCount;
        data(count, compression_);
    }

    // io::readData: `count` values, raw or as one Blosc or zip chunk behind a 64-bit size
    // (negative for a chunk stored uncompressed), which must be the size expected.
    // OpenVDB reads an uncompressed chunk of the declared size into a buffer of the
    // expected size before comparing the two (a heap overflow; a fuzz finding).
    void data(uint64_t count, uint32_t compression) {
        if (half_ && count == 0) return;  // the half reader reads nothing then
        const uint64_t bytes = count * (half_ ? kHalfBytes : kFloatBytes);
        if (!(compression & (kCompressBlosc | kCompressZip))) return skip(bytes, "a node's values");
        const int64_t stored = readI64("a data chunk's size");
        if (stored <= 0) {
            if (stored == std::numeric_limits<int64_t>::min() || uint64_t(-stored) != bytes)
                fail("grid '" + grid_ + "' has an uncompressed chunk of " +
                     std::to_string(stored == std::numeric_limits<int64_t>::min()
                                        ? uint64_t(1) << 63
                                        : uint64_t(-stored)) +
                     " bytes where " + std::to_string(bytes) + " are expected");
            return skip(bytes, "a data chunk");
        }
        if (compression & kCompressBlosc)
            return skipBloscBlock(uint64_t(stored), bytes, "a data chunk");
        skip(uint64_t(stored), "a data chunk");  // zlib bounds its output by the expected size
    }

    std::string path_;
    uint64_t size_;
    uint64_t bufferBytes_;
    std::unique_ptr<char[]> buffer_;
    std::ifstream in_;
    uint64_t pos_ = 0;
    uint64_t end_;
    std::string grid_;  // the grid being walked, for messages
    uint32_t version_ = 0;
    uint32_t fileCompression_ = 0;
    uint32_t compression_ = 0;
    bool half_ = false;
    std::vector<std::vector<uint8_t>> leafMasks_;  // of the tree being walked, in file order
};

}  // namespace

void checkVdbFile(const std::string& path, const std::string& gridName) {
    std::error_code ec;
    const uint64_t size = std::filesystem::file_size(path, ec);
    if (ec) return;  // missing or unreadable: OpenVDB's open gives the message
    VdbFileCheck check(path, size);
    if (!check.opened()) return;
    check.run(gridName);
}

}  // namespace ears
