// The one hash of hfgrid: 64-bit FNV-1a (Fowler, Noll & Vo; IETF draft-eastlake-fnv). Sweep run
// keys, map file fingerprints and read-out noise seeds are built from its values, so it must stay
// bit-exact: changing it would orphan every sweep CSV that resumes by run key.
#pragma once

#include <cstdint>
#include <string_view>

namespace hfgrid {

inline constexpr std::uint64_t kFnv64Offset = 0xcbf29ce484222325ULL;
inline constexpr std::uint64_t kFnv64Prime = 0x100000001b3ULL;

/// FNV-1a 64 of `bytes`, continuing from `h` (the offset basis for a fresh hash).
constexpr std::uint64_t fnv1a64(std::string_view bytes, std::uint64_t h = kFnv64Offset) {
  for (char c : bytes) {
    h ^= static_cast<std::uint8_t>(c);
    h *= kFnv64Prime;
  }
  return h;
}

}  // namespace hfgrid
