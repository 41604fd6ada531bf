// The engine's tree of windows, one record per window made, in 8 bytes
// (internal; engine.hpp).
//
// Exact mode keeps a record of every window, enough to replay it exactly
// and to trace paths back: tens of records per face.
// Unpacked, a record is 12 bytes (two int32 and four one-byte fields);
// packed, the halfedge takes 24 bits of a second word and the four small
// fields, two bits each, the other 8. A solve fills these records in fresh
// memory, which costs page faults and zeroing per byte. Meshes of more than
// 2^24 halfedges (about 5.6M faces)
// keep each record's top 8 bits of the halfedge in a byte array beside it.
#pragma once

#include <cstdint>

#include "../support/chunked_vector.hpp"
#include "systole/mesh/halfedge_mesh.hpp"
#include "window_step.hpp"

namespace systole::geodesic::detail {

using support::ChunkedVector;

struct WindowRecord {
  std::int32_t parent;  // -1 for a root
  mesh::Index h;
  // Roots of point sources: which of the face's edges (0-2); else -1.
  std::int8_t k;
  Side side;
  End e0, e1;
};

class WindowRecords {
 public:
  /// For a mesh of `halfedges` halfedges.
  explicit WindowRecords(mesh::Index halfedges) : wide_(static_cast<std::uint32_t>(halfedges) > kLowMask + 1) {}

  void push_back(const WindowRecord& r) {
    const auto h = static_cast<std::uint32_t>(r.h);
    const std::uint32_t small = static_cast<std::uint32_t>(r.k + 1) | (static_cast<std::uint32_t>(r.side) << 2) |
                                (static_cast<std::uint32_t>(r.e0) << 4) | (static_cast<std::uint32_t>(r.e1) << 6);
    packed_.push_back(static_cast<std::uint32_t>(r.parent) | static_cast<std::uint64_t>((h & kLowMask) | (small << 24)) << 32);
    if (wide_) high_.push_back(static_cast<std::uint8_t>(h >> 24));
  }
  WindowRecord operator[](std::size_t i) const {
    const std::uint64_t p = packed_[i];
    const auto hi = static_cast<std::uint32_t>(p >> 32);
    std::uint32_t h = hi & kLowMask;
    if (wide_) h |= static_cast<std::uint32_t>(high_[i]) << 24;
    const std::uint32_t small = hi >> 24;
    return {static_cast<std::int32_t>(static_cast<std::uint32_t>(p)),
            static_cast<mesh::Index>(h),
            static_cast<std::int8_t>(static_cast<int>(small & 3) - 1),
            static_cast<Side>((small >> 2) & 3),
            static_cast<End>((small >> 4) & 3),
            static_cast<End>((small >> 6) & 3)};
  }
  std::size_t size() const { return packed_.size(); }

 private:
  static constexpr std::uint32_t kLowMask = (1u << 24) - 1;
  bool wide_;
  ChunkedVector<std::uint64_t, 18> packed_;  // (2 MB blocks: one huge page each)
  ChunkedVector<std::uint8_t, 21> high_;     // wide meshes only
};

}  // namespace systole::geodesic::detail
