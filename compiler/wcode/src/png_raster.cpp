// PNG encoding: the indexed rasters of the pictures, and raw gray or RGB images (the jacquard image).
#include "png_raster.hpp"

#include <libdeflate.h>

#include <algorithm>
#include <cstring>
#include <memory>

#include <fmt/core.h>

#include "weave/diag/diagnostics.hpp"

namespace weave::wcode {

Raster::Raster(int w, int h)
    : width_(w), height_(h), palette_{{255, 255, 255}}, px_(static_cast<std::size_t>(w) * static_cast<std::size_t>(h), 0) {}

int Raster::slot(Rgb c) {
  if (palette_.empty()) return -1;
  // A map is drawn cell by cell, tens of thousands of fills with a few colours: the last one's
  // index first.
  if (last_slot_ >= 0 && palette_[static_cast<std::size_t>(last_slot_)] == c) return last_slot_;
  for (std::size_t k = 0; k < palette_.size(); ++k)
    if (palette_[k] == c) return last_slot_ = static_cast<int>(k);
  if (palette_.size() < 256) {
    palette_.push_back(c);
    return last_slot_ = static_cast<int>(palette_.size() - 1);
  }
  // A 257th colour: every pixel becomes its RGB.
  std::vector<std::uint8_t> rgb(px_.size() * 3);
  for (std::size_t k = 0; k < px_.size(); ++k) {
    const Rgb& p = palette_[px_[k]];
    rgb[3 * k] = p.r;
    rgb[3 * k + 1] = p.g;
    rgb[3 * k + 2] = p.b;
  }
  px_ = std::move(rgb);
  palette_.clear();
  last_slot_ = -1;
  return -1;
}

void Raster::fill(int x0, int y0, int w, int h, Rgb c) {
  const int xa = std::max(0, x0), xb = std::min(width_, x0 + w);
  const int ya = std::max(0, y0), yb = std::min(height_, y0 + h);
  if (xa >= xb || ya >= yb) return;
  const int index = slot(c);
  const auto n = static_cast<std::size_t>(xb - xa);
  if (index >= 0) {
    std::uint8_t* p = px_.data() + static_cast<std::size_t>(ya) * static_cast<std::size_t>(width_) + static_cast<std::size_t>(xa);
    for (int y = ya; y < yb; ++y, p += width_) std::memset(p, index, n);
    return;
  }
  for (int y = ya; y < yb; ++y) {
    std::uint8_t* p = px_.data() + static_cast<std::size_t>(y) * stride() + static_cast<std::size_t>(xa) * 3;
    for (std::size_t k = 0; k < n; ++k, p += 3) {
      p[0] = c.r;
      p[1] = c.g;
      p[2] = c.b;
    }
  }
}

void Raster::repeat_row(int x0, int w, int from, int n) {
  const int xa = std::max(0, x0), xb = std::min(width_, x0 + w);
  if (xa >= xb || from < 0 || from >= height_) return;
  const std::size_t bpp = palette_.empty() ? 3 : 1;
  const std::uint8_t* src = row(from) + static_cast<std::size_t>(xa) * bpp;
  const std::size_t bytes = static_cast<std::size_t>(xb - xa) * bpp;
  const int last = static_cast<int>(std::min<long long>(height_ - 1, static_cast<long long>(from) + n));
  for (int y = from + 1; y <= last; ++y)
    std::memcpy(px_.data() + static_cast<std::size_t>(y) * stride() + static_cast<std::size_t>(xa) * bpp, src, bytes);
}

Rgb Raster::at(int x, int y) const {
  const std::uint8_t* p = row(y);
  if (!palette_.empty()) return palette_[p[x]];
  p += static_cast<std::size_t>(x) * 3;
  return {p[0], p[1], p[2]};
}

namespace {

// The container is written here: the signature, IHDR, PLTE for an indexed picture, the image
// data as one zlib stream of unfiltered rows, IEND, each chunk with its CRC-32. libdeflate
// compresses the whole stream in one call, 1.7-1.9 times quicker than zlib's level 3 streaming
// it row by row through libpng (bench/notes.md, issue 23, stop 30).
constexpr unsigned char kSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
constexpr int kColourGray = 0, kColourRgb = 2, kColourPalette = 3;
// A chunk holds at most 2^31 - 1 bytes; longer image data goes in several IDAT chunks.
constexpr std::size_t kMaxChunk = std::size_t{1} << 30;
// Flat colour blocks, rows in runs: libdeflate's level 1 is its quickest, and its files are
// smaller than zlib's level 3 on every picture of the Table 1 rows.
constexpr int kDeflateLevel = 1;

void put_u32(std::string& out, std::uint32_t v) {
  const char b[4] = {static_cast<char>(v >> 24), static_cast<char>(v >> 16), static_cast<char>(v >> 8),
                     static_cast<char>(v)};
  out.append(b, 4);
}

// Closes the chunk that starts at `at` (4 bytes for its length, then its type and data, up to
// the end of `out`): writes its length and appends its CRC-32.
void close_chunk(std::string& out, std::size_t at) {
  const std::size_t n = out.size() - at - 8;
  for (int k = 0; k < 4; ++k) out[at + static_cast<std::size_t>(k)] = static_cast<char>(n >> (24 - 8 * k));
  put_u32(out, libdeflate_crc32(0, out.data() + at + 4, n + 4));
}

void put_chunk(std::string& out, const char (&type)[5], const std::string& data) {
  const std::size_t at = out.size();
  out.append(4, '\0');
  out.append(type, 4);
  out += data;
  close_chunk(out, at);
}

// The picture as the header describes it: colour type and depth, the palette of an indexed
// picture; its rows (top row first, stride() bytes each) come from encode_or_throw's `put_row`.
struct Layout {
  int width = 0;
  int height = 0;
  int colour_type = kColourRgb;
  int bit_depth = 8;
  std::vector<Rgb> palette;
  std::size_t stride() const {
    const int channels = colour_type == kColourRgb ? 3 : 1;
    return (static_cast<std::size_t>(width) * static_cast<std::size_t>(channels * bit_depth) + 7) / 8;
  }
};

struct Compressor {
  libdeflate_compressor* c = libdeflate_alloc_compressor(kDeflateLevel);
  Compressor() = default;
  Compressor(const Compressor&) = delete;
  Compressor& operator=(const Compressor&) = delete;
  ~Compressor() { libdeflate_free_compressor(c); }
};

// `put_row(y, dst, above)` writes row y's stride() bytes to dst; `above` holds row y - 1's
// (nullptr for row 0), which a row like the one above can copy. A picture a PNG cannot hold is
// the user's to change: an error that says so, never an assertion.
template <typename PutRow>
std::string encode_or_throw(const Layout& l, PutRow put_row) {
  if (l.width > kMaxPngSide || l.height > kMaxPngSide)
    throw diag::UserError(fmt::format("cannot write a {} x {} pixel picture: PNG pictures are limited to {} pixels a "
                                      "side; leave out the picture or draw a smaller part",
                                      l.width, l.height, kMaxPngSide));
  if (l.width < 1 || l.height < 1)
    throw diag::UserError(fmt::format("cannot encode the {} x {} pixel picture: a PNG has at least one pixel", l.width, l.height));
  // The rows as the image data holds them: a filter byte (0: none), then the row's bytes.
  const std::size_t stride = l.stride(), line = stride + 1;
  // Buffers written in full before they are read: allocated, not zeroed.
  const std::size_t raw_size = line * static_cast<std::size_t>(l.height);
  std::unique_ptr<std::uint8_t[]> raw(new std::uint8_t[raw_size]);
  for (int y = 0; y < l.height; ++y) {
    std::uint8_t* p = raw.get() + line * static_cast<std::size_t>(y);
    p[0] = 0;
    put_row(y, p + 1, y > 0 ? p + 1 - line : nullptr);
  }
  const Compressor deflate;
  if (!deflate.c)
    throw diag::UserError(fmt::format("cannot encode the {} x {} pixel picture: out of memory", l.width, l.height));
  const std::size_t bound = libdeflate_zlib_compress_bound(deflate.c, raw_size);
  std::unique_ptr<char[]> z(new char[bound]);
  const std::size_t zn = libdeflate_zlib_compress(deflate.c, raw.get(), raw_size, z.get(), bound);
  WEAVE_ASSERT(zn > 0, "the compressed image data fits its bound");
  raw.reset();

  std::string out(reinterpret_cast<const char*>(kSignature), sizeof kSignature);
  out.reserve(64 + 3 * l.palette.size() + zn + 12 * (zn / kMaxChunk + 1));
  std::string ihdr;
  put_u32(ihdr, static_cast<std::uint32_t>(l.width));
  put_u32(ihdr, static_cast<std::uint32_t>(l.height));
  ihdr += {static_cast<char>(l.bit_depth), static_cast<char>(l.colour_type), 0, 0, 0};  // deflate, no filter types, no interlace
  put_chunk(out, "IHDR", ihdr);
  if (!l.palette.empty()) {
    std::string plte;
    for (const Rgb& c : l.palette) plte += {static_cast<char>(c.r), static_cast<char>(c.g), static_cast<char>(c.b)};
    put_chunk(out, "PLTE", plte);
  }
  for (std::size_t done = 0; done < zn;) {
    const std::size_t n = std::min(kMaxChunk, zn - done), at = out.size();
    out.append(4, '\0');
    out.append("IDAT", 4);
    out.append(z.get() + done, n);
    close_chunk(out, at);
    done += n;
  }
  put_chunk(out, "IEND", std::string());
  return out;
}

// `width` indices of `bits` bits each from `src`, packed into bytes, the first pixel in the
// most significant bits, the last byte padded with zeros.
template <int bits>
void pack(const std::uint8_t* src, int width, std::uint8_t* out) {
  constexpr int per_byte = 8 / bits;
  const int full = width / per_byte;
  for (int k = 0; k < full; ++k, src += per_byte) {
    unsigned b = 0;
    for (int q = 0; q < per_byte; ++q) b = (b << bits) | src[q];
    out[k] = static_cast<std::uint8_t>(b);
  }
  if (const int rest = width - full * per_byte; rest > 0) {
    unsigned b = 0;
    for (int q = 0; q < per_byte; ++q) b = (b << bits) | (q < rest ? src[q] : 0u);
    out[full] = static_cast<std::uint8_t>(b);
  }
}

}  // namespace

std::string encode_png(const Raster& r) {
  Layout l;
  l.width = r.width();
  l.height = r.height();
  const auto copy = [&r](std::size_t n) {
    return [&r, n](int y, std::uint8_t* dst, const std::uint8_t*) { std::memcpy(dst, r.row(y), n); };
  };
  if (r.palette().empty()) return encode_or_throw(l, copy(l.stride()));
  l.colour_type = kColourPalette;
  const std::size_t colours = r.palette().size();
  l.bit_depth = colours <= 2 ? 1 : colours <= 4 ? 2 : colours <= 16 ? 4 : 8;
  l.palette = r.palette();
  if (l.bit_depth == 8) return encode_or_throw(l, copy(l.stride()));
  // Packed rows, most significant bits first; a row like the one above (a map's cells are
  // several pixels tall) is copied, not packed again.
  const auto width = static_cast<std::size_t>(l.width), stride = l.stride();
  return encode_or_throw(l, [&r, &l, width, stride](int y, std::uint8_t* dst, const std::uint8_t* above) {
    if (above && std::memcmp(r.row(y), r.row(y - 1), width) == 0) std::memcpy(dst, above, stride);
    else if (l.bit_depth == 4) pack<4>(r.row(y), l.width, dst);
    else if (l.bit_depth == 2) pack<2>(r.row(y), l.width, dst);
    else pack<1>(r.row(y), l.width, dst);
  });
}

std::size_t RawImage::stride() const {
  return (static_cast<std::size_t>(width) * (rgb ? 3 : 1) * static_cast<std::size_t>(bit_depth) + 7) / 8;
}

std::string encode_png(const RawImage& image) {
  WEAVE_ASSERT(image.width >= 1 && image.height >= 1 && (image.bit_depth == 8 || (!image.rgb && image.bit_depth == 1)) &&
                   image.data.size() == image.stride() * static_cast<std::size_t>(image.height),
               "encode_png needs 8-bit RGB or 1/8-bit gray rows of the image's size");
  Layout l;
  l.width = image.width;
  l.height = image.height;
  l.colour_type = image.rgb ? kColourRgb : kColourGray;
  l.bit_depth = image.bit_depth;
  const std::size_t stride = image.stride();
  return encode_or_throw(l, [&image, stride](int y, std::uint8_t* dst, const std::uint8_t*) {
    std::memcpy(dst, image.data.data() + static_cast<std::size_t>(y) * stride, stride);
  });
}

}  // namespace weave::wcode
