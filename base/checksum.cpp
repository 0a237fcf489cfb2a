#include "base/checksum.hpp"

#include <array>
#include <bit>
#include <cstring>

namespace hysim::base {

namespace {
constexpr std::array<std::uint32_t, 256> make_crc_table() {
  std::array<std::uint32_t, 256> table{};
  for (std::uint32_t i = 0; i < 256; ++i) {
    std::uint32_t c = i;
    for (int k = 0; k < 8; ++k) c = (c & 1u) ? (c >> 1) ^ 0x82F63B78u : c >> 1;
    table[i] = c;
  }
  return table;
}
constexpr auto kCrcTable = make_crc_table();
constexpr std::uint64_t kFnvPrime = 0x100000001B3ULL;

std::uint64_t fmix64(std::uint64_t k) {
  k ^= k >> 33;
  k *= 0xFF51AFD7ED558CCDULL;
  k ^= k >> 33;
  k *= 0xC4CEB9FE1A85EC53ULL;
  k ^= k >> 33;
  return k;
}
}  // namespace

std::uint32_t crc32c(std::span<const std::byte> bytes, std::uint32_t crc) {
  crc = ~crc;
  for (const std::byte b : bytes) crc = kCrcTable[(crc ^ static_cast<std::uint8_t>(b)) & 0xFFu] ^ (crc >> 8);
  return ~crc;
}

void StateHasher::update(std::span<const std::byte> bytes) {
  length_ += bytes.size();
  std::size_t i = 0;
  // Whole words straight from memory on little-endian hosts (the byte loop gives the same value).
  if constexpr (std::endian::native == std::endian::little) {
    for (; pending_size_ == 0 && i + 8 <= bytes.size(); i += 8) {
      std::uint64_t word = 0;
      std::memcpy(&word, bytes.data() + i, 8);
      h_ = (h_ ^ word) * kFnvPrime;
    }
  }
  for (const std::byte b : bytes.subspan(i)) {
    pending_ |= static_cast<std::uint64_t>(static_cast<std::uint8_t>(b)) << (8 * pending_size_);
    if (++pending_size_ == 8) {
      h_ = (h_ ^ pending_) * kFnvPrime;
      pending_ = 0;
      pending_size_ = 0;
    }
  }
}

std::uint64_t StateHasher::digest() const {
  std::uint64_t h = h_;
  if (pending_size_ > 0) h = (h ^ pending_) * kFnvPrime;
  h = (h ^ length_) * kFnvPrime;
  return fmix64(h);
}

std::uint64_t state_hash(std::span<const std::byte> bytes) {
  StateHasher hasher;
  hasher.update(bytes);
  return hasher.digest();
}

}  // namespace hysim::base
