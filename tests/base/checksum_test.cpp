#include "base/checksum.hpp"

#include <gtest/gtest.h>

#include <cstring>
#include <string_view>
#include <vector>

namespace hysim::base {
namespace {

std::span<const std::byte> bytes(std::string_view s) { return std::as_bytes(std::span(s.data(), s.size())); }

TEST(Crc32c, StandardCheckValues) {
  EXPECT_EQ(crc32c(bytes("123456789")), 0xE3069283u);  // the CRC catalogue's check value
  EXPECT_EQ(crc32c(bytes("")), 0u);
  // RFC 3720 B.4: 32 bytes of zeros, and of 0xFF.
  const std::vector<std::byte> zeros(32, std::byte{0}), ones(32, std::byte{0xFF});
  EXPECT_EQ(crc32c(zeros), 0x8A9136AAu);
  EXPECT_EQ(crc32c(ones), 0x62A8AB43u);
  // Continuation equals one pass.
  EXPECT_EQ(crc32c(bytes("6789"), crc32c(bytes("12345"))), 0xE3069283u);
}

// An independent transcription of the documented algorithm, byte by byte.
std::uint64_t reference_hash(std::string_view s) {
  std::uint64_t h = 0xCBF29CE484222325ULL;
  for (std::size_t i = 0; i < s.size(); i += 8) {
    std::uint64_t word = 0;
    for (std::size_t k = 0; k < 8 && i + k < s.size(); ++k)
      word |= static_cast<std::uint64_t>(static_cast<unsigned char>(s[i + k])) << (8 * k);
    h = (h ^ word) * 0x100000001B3ULL;
  }
  h = (h ^ s.size()) * 0x100000001B3ULL;
  h ^= h >> 33;
  h *= 0xFF51AFD7ED558CCDULL;
  h ^= h >> 33;
  h *= 0xC4CEB9FE1A85EC53ULL;
  h ^= h >> 33;
  return h;
}

TEST(StateHash, MatchesTheDocumentedAlgorithmAndIgnoresSplitting) {
  const std::string text = "hysim state: 0123456789abcdefghijklmnopqrstuvwxyz";
  for (std::size_t n = 0; n <= text.size(); ++n) {
    const std::string_view s(text.data(), n);
    EXPECT_EQ(state_hash(bytes(s)), reference_hash(s)) << n;
    for (std::size_t cut = 0; cut <= n; ++cut) {
      StateHasher h;
      h.update(bytes(s.substr(0, cut)));
      h.update(bytes(s.substr(cut)));
      ASSERT_EQ(h.digest(), state_hash(bytes(s))) << n << " " << cut;
    }
  }
}

TEST(StateHash, EveryBitAndTheLengthMatter) {
  std::vector<double> state{1.0, -2.5, 3.25, 0.0, 1e-300};
  const std::uint64_t base = state_hash(std::as_bytes(std::span(state)));
  auto raw = std::vector<std::byte>(std::as_bytes(std::span(state)).begin(), std::as_bytes(std::span(state)).end());
  for (std::size_t bit = 0; bit < raw.size() * 8; ++bit) {
    auto flipped = raw;
    flipped[bit / 8] ^= static_cast<std::byte>(1u << (bit % 8));
    EXPECT_NE(state_hash(flipped), base) << bit;
  }
  raw.push_back(std::byte{0});
  EXPECT_NE(state_hash(raw), base);  // a trailing zero byte changes the length
  // -0.0 and 0.0 differ in their bits, so they hash differently: bit-identical means bits.
  const double pz = 0.0, nz = -0.0;
  EXPECT_NE(state_hash(std::as_bytes(std::span(&pz, 1))), state_hash(std::as_bytes(std::span(&nz, 1))));
}

}  // namespace
}  // namespace hysim::base
