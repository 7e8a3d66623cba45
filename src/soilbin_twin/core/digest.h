// SPDX-License-Identifier: MIT
#pragma once

#include <cstdint>
#include <string>

namespace soilbin_twin::core {

/// 64-bit FNV-1a of `bytes`, continuing from `h` (Fowler, Noll, Vo; offset basis and prime of
/// the 64-bit variant). For cache keys and content digests, not for security.
inline uint64_t fnv1a64(const std::string& bytes, uint64_t h = 1469598103934665603ull) {
  for (unsigned char c : bytes) {
    h ^= c;
    h *= 1099511628211ull;
  }
  return h;
}

/// 16 hexadecimal digits of `h`.
std::string hex16(uint64_t h);

/// FNV-1a of a file's bytes as hex16; throws std::runtime_error naming the file when it
/// cannot be read.
std::string fileDigest(const std::string& path);

}  // namespace soilbin_twin::core
