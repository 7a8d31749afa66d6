// Checksums for the journal: SHA-256 of the W-code file (header) and CRC-32 of each record.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

#include "weave/diag/crc32.hpp"

namespace weave::runtime {

/// Lower-case hex SHA-256 (FIPS 180-4) of `data`.
std::string sha256_hex(std::string_view data);
/// CRC-32 of each record (the one in diag, shared with the machine state file).
using diag::crc32;

}  // namespace weave::runtime
