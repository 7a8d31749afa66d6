// The byte stream of the link fuzz targets: raw bytes, or frames with their CRC made right.
#pragma once
#include <cstdint>
#include <vector>

#include "weave/protocol/protocol.hpp"

namespace weave::fuzz {

/// An input starting with SYNC is the link's bytes as they are (the seeds are recorded
/// streams). Any other input is a list of frames, each SEQ_LO SEQ_HI TYPE LEN PAYLOAD[LEN],
/// encoded with a correct length and CRC, so that mutations reach past the CRC check into the
/// message decoders; byte 0 is then a count of raw garbage bytes put before every frame (0-3).
inline std::vector<std::uint8_t> link_stream(const std::uint8_t* data, std::size_t size) {
  if (size == 0 || data[0] == protocol::kSync) return std::vector<std::uint8_t>(data, data + size);
  std::vector<std::uint8_t> out;
  const std::size_t garbage = data[0] & 3;
  std::size_t i = 1;
  while (i + 4 <= size) {
    protocol::Frame f;
    f.seq = static_cast<std::uint16_t>(data[i] | (data[i + 1] << 8));
    f.type = static_cast<protocol::Type>(data[i + 2]);
    std::size_t len = data[i + 3];
    i += 4;
    if (len > protocol::kMaxPayload) len = protocol::kMaxPayload;
    if (len > size - i) len = size - i;
    f.len = static_cast<std::uint8_t>(len);
    for (std::size_t k = 0; k < len; ++k) f.payload[k] = data[i + k];
    i += len;
    for (std::size_t g = 0; g < garbage; ++g) out.push_back(static_cast<std::uint8_t>(g * 0x55));
    std::uint8_t frame[protocol::kMaxFrame];
    const std::size_t n = protocol::encode(f, frame);
    out.insert(out.end(), frame, frame + n);
  }
  return out;
}

}  // namespace weave::fuzz
