// CRC-32 of a byte string: the checksum of every journal record and of the machine state file.
#pragma once

#include <cstdint>
#include <string_view>

namespace weave::diag {

/// CRC-32 (IEEE 802.3, reflected, as zlib's crc32) of `data`; "123456789" gives 0xCBF43926.
std::uint32_t crc32(std::string_view data);

}  // namespace weave::diag
