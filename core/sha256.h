// SHA-256 (FIPS 180-4) of bytes and files: the checksum recorded beside every render.
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

namespace ph {

// Incremental SHA-256: Update with any number of byte ranges, then Digest once.
class Sha256 {
 public:
  Sha256();
  void Update(std::string_view bytes);
  // The 32-byte digest of everything given to Update; the object must not be updated after.
  std::array<uint8_t, 32> Digest();
  // Digest as 64 lower-case hex digits.
  std::string HexDigest();

 private:
  void Block(const uint8_t* block);

  std::array<uint32_t, 8> h_;
  std::array<uint8_t, 64> buffer_{};
  size_t buffered_ = 0;
  uint64_t length_bytes_ = 0;
};

// The hex SHA-256 of `bytes`.
std::string Sha256Hex(std::string_view bytes);
// The hex SHA-256 of a file's contents; throws ph::Error naming the file when it cannot be read.
std::string Sha256OfFile(const std::filesystem::path& path);

}  // namespace ph
