// PNG encoding with libpng: the RGB rasters of the pictures, and raw gray or RGB images (the jacquard image).
#include "png_raster.hpp"

#include <png.h>

#include <fmt/core.h>

#include "weave/diag/diagnostics.hpp"

namespace weave::wcode {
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

// Rows of `stride` bytes from `data`, top row first, as libpng takes them.
bool encode_into(int width, int height, bool rgb, int bit_depth, const std::uint8_t* data, std::size_t stride,
                 std::string& out, PngMessages& messages) {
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
  png_set_IHDR(png, info, static_cast<png_uint_32>(width), static_cast<png_uint_32>(height), bit_depth,
               rgb ? PNG_COLOR_TYPE_RGB : PNG_COLOR_TYPE_GRAY, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT,
               PNG_FILTER_TYPE_DEFAULT);
  // Flat colour blocks: unfiltered rows and zlib's fastest level are several times quicker than
  // libpng's defaults (adaptive filters, level 6) and the files stay small.
  png_set_filter(png, PNG_FILTER_TYPE_BASE, PNG_FILTER_NONE);
  png_set_compression_level(png, 1);
  png_write_info(png, info);
  for (int y = 0; y < height; ++y) png_write_row(png, const_cast<std::uint8_t*>(data) + static_cast<std::size_t>(y) * stride);
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  return true;
}

// A picture libpng refuses (in practice: too large) is the user's to change: an error that
// says so, with libpng's reason and its limit, never an assertion.
void encode_or_throw(int width, int height, bool rgb, int bit_depth, const std::uint8_t* data, std::size_t stride,
                     std::string& out) {
  if (width > kMaxPngSide || height > kMaxPngSide)
    throw diag::UserError(fmt::format("cannot write a {} x {} pixel picture: PNG pictures are limited to {} pixels a "
                                      "side; leave out the picture or draw a smaller part",
                                      width, height, kMaxPngSide));
  PngMessages messages;
  if (!encode_into(width, height, rgb, bit_depth, data, stride, out, messages))
    throw diag::UserError(fmt::format("cannot encode the {} x {} pixel picture: {}", width, height,
                                      messages.error.empty() ? "libpng failed" : messages.error));
}

}  // namespace

std::string encode_png(const Raster& r) {
  std::string out;
  encode_or_throw(r.width, r.height, true, 8, r.px.data(), static_cast<std::size_t>(r.width) * 3, out);
  return out;
}

std::size_t RawImage::stride() const {
  return (static_cast<std::size_t>(width) * (rgb ? 3 : 1) * static_cast<std::size_t>(bit_depth) + 7) / 8;
}

std::string encode_png(const RawImage& image) {
  WEAVE_ASSERT(image.width >= 1 && image.height >= 1 && (image.bit_depth == 8 || (!image.rgb && image.bit_depth == 1)) &&
                   image.data.size() == image.stride() * static_cast<std::size_t>(image.height),
               "encode_png needs 8-bit RGB or 1/8-bit gray rows of the image's size");
  std::string out;
  encode_or_throw(image.width, image.height, image.rgb, image.bit_depth, image.data.data(), image.stride(), out);
  return out;
}

}  // namespace weave::wcode
