// Checksums for the journal: SHA-256 of the W-code file (header) and CRC-32 of each record.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

namespace weave::runtime {

/// Lower-case hex SHA-256 (FIPS 180-4) of `data`.
std::string sha256_hex(std::string_view data);
/// CRC-32 (IEEE 802.3, reflected, as zlib's crc32) of `data`.
std::uint32_t crc32(std::string_view data);

}  // namespace weave::runtime
