// Checksums and hashes of hysim's own file formats: CRC-32C frames a recording's records, and a
// 64-bit state hash fingerprints the simulation state for replay verification.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>

namespace hysim::base {

//! CRC-32C (Castagnoli, reflected polynomial 0x82F63B78), as in iSCSI / ext4; crc32c("123456789")
//! is 0xE3069283. `crc` continues a previous value (0 to start).
std::uint32_t crc32c(std::span<const std::byte> bytes, std::uint32_t crc = 0);

//! 64-bit hash of a simulation state fed as byte spans (positions, velocities, ...): FNV-1a over
//! little-endian 64-bit words (FNV offset basis and prime), the final partial word padded with
//! zeros and mixed with the total length, then the MurmurHash3 fmix64 finaliser. Word-wise, so
//! hashing a state of 100 k doubles costs about 100 k multiplies. The result depends only on the
//! bytes in order, not on how they were split into update() calls.
class StateHasher {
 public:
  void update(std::span<const std::byte> bytes);
  template <class T>
  void update_values(std::span<const T> values) {
    update(std::as_bytes(values));
  }
  std::uint64_t digest() const;

 private:
  std::uint64_t h_ = 0xCBF29CE484222325ULL;
  std::uint64_t length_ = 0;
  std::uint64_t pending_ = 0;     // bytes of the current partial word, little-endian
  std::size_t pending_size_ = 0;  // 0..7
};

//! The hash of one span (StateHasher with a single update).
std::uint64_t state_hash(std::span<const std::byte> bytes);

}  // namespace hysim::base
