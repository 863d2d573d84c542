// PNG input and output through libpng's classic API (libpng-manual.txt, "Reading PNG files",
// "Writing PNG files"). libpng reports errors by longjmp to the setjmp point; no C++ exception
// crosses libpng. Each setjmp sits in a function that owns no objects with destructors and keeps
// its state in a heap-allocated struct, so nothing is skipped or left indeterminate by longjmp.
#include <png.h>

#include <cerrno>
#include <csetjmp>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <memory>

#include "hfgrid/core/error.h"
#include "hfgrid/core/png_image.h"

namespace hfgrid {

namespace {

struct PngState {
  std::FILE* fp = nullptr;
  png_structp png = nullptr;
  png_infop info = nullptr;
  char message[256] = {};
  long file_bytes = 0;
  // read results
  png_uint_32 width = 0, height = 0;
  int channels = 0, bit_depth = 0;
  std::vector<unsigned char> pixels;
  std::vector<png_bytep> rows;
};

extern "C" void hfgrid_png_error(png_structp png, png_const_charp msg) {
  auto* st = static_cast<PngState*>(png_get_error_ptr(png));
  std::snprintf(st->message, sizeof st->message, "%s", msg ? msg : "libpng error");
  png_longjmp(png, 1);
}

extern "C" void hfgrid_png_warning(png_structp, png_const_charp) {}

/// Decodes st->fp into st->pixels (rows top first, as stored); false with st->message on error.
bool decode(PngState* st) {
  if (setjmp(png_jmpbuf(st->png))) return false;
  png_init_io(st->png, st->fp);
  png_read_info(st->png, st->info);
  const int color_type = png_get_color_type(st->png, st->info);
  const int depth = png_get_bit_depth(st->png, st->info);
  if (color_type == PNG_COLOR_TYPE_PALETTE) png_set_palette_to_rgb(st->png);
  if (color_type == PNG_COLOR_TYPE_GRAY && depth < 8) png_set_expand_gray_1_2_4_to_8(st->png);
  if (png_get_valid(st->png, st->info, PNG_INFO_tRNS)) png_set_tRNS_to_alpha(st->png);
  png_set_interlace_handling(st->png);
  png_read_update_info(st->png, st->info);
  st->width = png_get_image_width(st->png, st->info);
  st->height = png_get_image_height(st->png, st->info);
  st->channels = png_get_channels(st->png, st->info);
  st->bit_depth = png_get_bit_depth(st->png, st->info);
  const std::size_t rowbytes = png_get_rowbytes(st->png, st->info);
  const auto cells = static_cast<unsigned long long>(st->width) * st->height;
  if (cells > static_cast<unsigned long long>(GridShape::kMaxCells)) {
    std::snprintf(st->message, sizeof st->message, "image %lux%lu is too large for memory",
                  static_cast<unsigned long>(st->width), static_cast<unsigned long>(st->height));
    return false;
  }
  // Deflate compresses at most 1032:1 (RFC 1951: a 258-byte match in as little as ~2 bits), so a
  // file too short for its announced size is corrupt; refuse it before allocating the raster.
  const double raw_bytes = (static_cast<double>(rowbytes) + 1.0) * st->height;
  if (raw_bytes > 1100.0 * static_cast<double>(st->file_bytes) + 65536.0) {
    std::snprintf(
        st->message, sizeof st->message,
        "image %lux%lu cannot be stored in %ld bytes: truncated or corrupt, or too large for memory",
        static_cast<unsigned long>(st->width), static_cast<unsigned long>(st->height), st->file_bytes);
    return false;
  }
  st->pixels.resize(rowbytes * st->height);
  st->rows.resize(st->height);
  for (png_uint_32 y = 0; y < st->height; ++y) st->rows[y] = st->pixels.data() + y * rowbytes;
  png_read_image(st->png, st->rows.data());
  png_read_end(st->png, nullptr);
  return true;
}

bool encode(PngState* st, const Image* img, const std::vector<png_bytep>* rows) {
  if (setjmp(png_jmpbuf(st->png))) return false;
  png_init_io(st->png, st->fp);
  static constexpr int kTypes[] = {PNG_COLOR_TYPE_GRAY, PNG_COLOR_TYPE_GRAY_ALPHA, PNG_COLOR_TYPE_RGB,
                                   PNG_COLOR_TYPE_RGB_ALPHA};
  png_set_IHDR(st->png, st->info, static_cast<png_uint_32>(img->width), static_cast<png_uint_32>(img->height),
               img->max_value > 255 ? 16 : 8, kTypes[img->channels - 1], PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(st->png, st->info);
  png_write_image(st->png, const_cast<png_bytepp>(rows->data()));
  png_write_end(st->png, nullptr);
  return true;
}

}  // namespace

Image read_png(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw InputError(where(path, 0, "cannot open: is a directory"));
  auto st = std::make_unique<PngState>();
  st->fp = std::fopen(path.c_str(), "rb");
  if (!st->fp) throw InputError(where(path, 0, std::string("cannot open: ") + std::strerror(errno)));
  unsigned char sig[8] = {};
  const std::size_t got = std::fread(sig, 1, 8, st->fp);
  if (got != 8 || png_sig_cmp(sig, 0, 8) != 0) {
    std::fclose(st->fp);
    throw InputError(where(path, 0, "not a PNG file (bad signature)"));
  }
  std::fseek(st->fp, 0, SEEK_END);
  st->file_bytes = std::ftell(st->fp);
  std::rewind(st->fp);
  st->png = png_create_read_struct(PNG_LIBPNG_VER_STRING, st.get(), hfgrid_png_error, hfgrid_png_warning);
  if (st->png) st->info = png_create_info_struct(st->png);
  bool ok = st->png && st->info;
  if (!ok) std::snprintf(st->message, sizeof st->message, "libpng initialisation failed");
  if (ok) ok = decode(st.get());
  png_destroy_read_struct(st->png ? &st->png : nullptr, st->info ? &st->info : nullptr, nullptr);
  std::fclose(st->fp);
  if (!ok) throw InputError(where(path, 0, std::string("bad PNG: ") + st->message));

  Image img;
  img.width = st->width;
  img.height = st->height;
  img.channels = st->channels;
  img.max_value = st->bit_depth == 16 ? 65535 : 255;
  const std::size_t n =
      static_cast<std::size_t>(img.width * img.height) * static_cast<std::size_t>(img.channels);
  img.samples.resize(n);
  const unsigned char* p = st->pixels.data();
  if (st->bit_depth == 16) {
    for (std::size_t i = 0; i < n; ++i)
      img.samples[i] = static_cast<std::uint16_t>(p[2 * i] << 8 | p[2 * i + 1]);
  } else {
    for (std::size_t i = 0; i < n; ++i) img.samples[i] = p[i];
  }
  return img;
}

void write_png(const std::string& path, const Image& image) {
  if (image.channels < 1 || image.channels > 4)
    throw InputError(where(path, 0, "a PNG has 1 to 4 channels, not " + std::to_string(image.channels)));
  if (image.max_value != 255 && image.max_value != 65535)
    throw InputError(where(
        path, 0,
        "PNG samples are 8 bit (max 255) or 16 bit (max 65535), not max " + std::to_string(image.max_value)));
  if (image.width <= 0 || image.height <= 0 || image.width > 0x7fffffff || image.height > 0x7fffffff)
    throw InputError(
        where(path, 0, "bad image size " + std::to_string(image.width) + "x" + std::to_string(image.height)));
  const std::size_t per_row =
      static_cast<std::size_t>(image.width) * static_cast<std::size_t>(image.channels);
  if (image.samples.size() != per_row * static_cast<std::size_t>(image.height))
    throw InputError(where(path, 0,
                           "image has " + std::to_string(image.samples.size()) + " samples, expected " +
                               std::to_string(per_row * static_cast<std::size_t>(image.height))));
  const bool wide = image.max_value > 255;
  std::vector<unsigned char> bytes(image.samples.size() * (wide ? 2 : 1));
  for (std::size_t i = 0; i < image.samples.size(); ++i) {
    if (wide) {
      bytes[2 * i] = static_cast<unsigned char>(image.samples[i] >> 8);
      bytes[2 * i + 1] = static_cast<unsigned char>(image.samples[i] & 0xff);
    } else {
      bytes[i] = static_cast<unsigned char>(image.samples[i]);
    }
  }
  std::vector<png_bytep> rows(static_cast<std::size_t>(image.height));
  for (std::size_t y = 0; y < rows.size(); ++y) rows[y] = bytes.data() + y * per_row * (wide ? 2 : 1);

  auto st = std::make_unique<PngState>();
  st->fp = std::fopen(path.c_str(), "wb");
  if (!st->fp)
    throw InputError(where(path, 0, std::string("cannot open for writing: ") + std::strerror(errno)));
  st->png = png_create_write_struct(PNG_LIBPNG_VER_STRING, st.get(), hfgrid_png_error, hfgrid_png_warning);
  if (st->png) st->info = png_create_info_struct(st->png);
  bool ok = st->png && st->info;
  if (!ok) std::snprintf(st->message, sizeof st->message, "libpng initialisation failed");
  if (ok) ok = encode(st.get(), &image, &rows);
  png_destroy_write_struct(st->png ? &st->png : nullptr, st->info ? &st->info : nullptr);
  const bool close_failed = std::fclose(st->fp) != 0;
  if (!ok) throw InputError(where(path, 0, std::string("writing PNG failed: ") + st->message));
  if (close_failed) throw InputError(where(path, 0, std::string("write failed: ") + std::strerror(errno)));
}

}  // namespace hfgrid
