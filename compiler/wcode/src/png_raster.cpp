// PNG encoding with libpng: the indexed rasters of the pictures, and raw gray or RGB images (the jacquard image).
#include "png_raster.hpp"

#include <png.h>

#include <algorithm>
#include <cstring>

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

// libpng reports errors by longjmp; nothing with a destructor lives between setjmp and the calls.
void write_bytes(png_structp p, png_bytep data, png_size_t n) {
  static_cast<std::string*>(png_get_io_ptr(p))->append(reinterpret_cast<const char*>(data), n);
}
void flush_nothing(png_structp) {}

// libpng's own handlers print to stderr; ours keep the message for our error instead
// (errors) or drop it (warnings: nothing the user can act on).
struct PngMessages {
  std::string error;
};
[[noreturn]] void on_png_error(png_structp p, png_const_charp msg) {
  if (auto* m = static_cast<PngMessages*>(png_get_error_ptr(p))) m->error = msg ? msg : "unknown libpng error";
  png_longjmp(p, 1);
}
void on_png_warning(png_structp, png_const_charp) {}

// The picture as libpng takes it: the header's colour type and depth, the palette of an
// indexed picture, and `row(y)` giving row y's bytes (top row first).
struct Layout {
  int width = 0;
  int height = 0;
  int colour_type = PNG_COLOR_TYPE_RGB;
  int bit_depth = 8;
  std::vector<png_color> palette;
};

template <typename Rows>
bool encode_into(const Layout& l, Rows& row, std::string& out, PngMessages& messages) {
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &messages, on_png_error, on_png_warning);
  if (!png) return false;
  png_infop info = png_create_info_struct(png);
  if (!info) {
    png_destroy_write_struct(&png, nullptr);
    return false;
  }
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    return false;
  }
  png_set_write_fn(png, &out, write_bytes, flush_nothing);
  png_set_IHDR(png, info, static_cast<png_uint_32>(l.width), static_cast<png_uint_32>(l.height), l.bit_depth,
               l.colour_type, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  if (!l.palette.empty()) {
    png_set_PLTE(png, info, l.palette.data(), static_cast<int>(l.palette.size()));
    // Every index is in the palette by construction: libpng's check would be one more pass
    // over every pixel (a fifth of the encoding time).
    png_set_check_for_invalid_index(png, 0);
  }
  // Flat colour blocks, rows in runs: unfiltered rows at zlib level 3 are as quick as level 1
  // and a fifth smaller; libpng's default adaptive filters take longer for larger files.
  png_set_filter(png, PNG_FILTER_TYPE_BASE, PNG_FILTER_NONE);
  png_set_compression_level(png, 3);
  png_write_info(png, info);
  for (int y = 0; y < l.height; ++y) png_write_row(png, const_cast<std::uint8_t*>(row(y)));
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  return true;
}

// A picture libpng refuses (in practice: too large) is the user's to change: an error that
// says so, with libpng's reason and its limit, never an assertion.
template <typename Rows>
std::string encode_or_throw(const Layout& l, Rows row) {
  if (l.width > kMaxPngSide || l.height > kMaxPngSide)
    throw diag::UserError(fmt::format("cannot write a {} x {} pixel picture: PNG pictures are limited to {} pixels a "
                                      "side; leave out the picture or draw a smaller part",
                                      l.width, l.height, kMaxPngSide));
  std::string out;
  PngMessages messages;
  if (!encode_into(l, row, out, messages))
    throw diag::UserError(fmt::format("cannot encode the {} x {} pixel picture: {}", l.width, l.height,
                                      messages.error.empty() ? "libpng failed" : messages.error));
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
  if (r.palette().empty()) return encode_or_throw(l, [&r](int y) { return r.row(y); });
  l.colour_type = PNG_COLOR_TYPE_PALETTE;
  const std::size_t colours = r.palette().size();
  l.bit_depth = colours <= 2 ? 1 : colours <= 4 ? 2 : colours <= 16 ? 4 : 8;
  for (const Rgb& c : r.palette()) l.palette.push_back({c.r, c.g, c.b});
  if (l.bit_depth == 8) return encode_or_throw(l, [&r](int y) { return r.row(y); });
  // Packed rows, most significant bits first; a row like the one above is packed once.
  std::vector<std::uint8_t> packed((static_cast<std::size_t>(l.width) * static_cast<std::size_t>(l.bit_depth) + 7) / 8);
  int packed_row = -1;
  return encode_or_throw(l, [&](int y) {
    const std::uint8_t* src = r.row(y);
    if (packed_row < 0 || std::memcmp(src, r.row(packed_row), static_cast<std::size_t>(l.width)) != 0) {
      if (l.bit_depth == 4) pack<4>(src, l.width, packed.data());
      else if (l.bit_depth == 2) pack<2>(src, l.width, packed.data());
      else pack<1>(src, l.width, packed.data());
      packed_row = y;
    }
    return packed.data();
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
  l.colour_type = image.rgb ? PNG_COLOR_TYPE_RGB : PNG_COLOR_TYPE_GRAY;
  l.bit_depth = image.bit_depth;
  const std::size_t stride = image.stride();
  return encode_or_throw(l, [&image, stride](int y) { return image.data.data() + static_cast<std::size_t>(y) * stride; });
}

}  // namespace weave::wcode
