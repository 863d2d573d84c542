// PNG input and output through libpng's classic API (libpng-manual.txt, "Reading PNG files",
// "Writing PNG files"). libpng reports errors by longjmp to the setjmp point; no C++ exception
// crosses libpng. Each setjmp sits in a function that owns no objects with destructors and keeps
// its state in a heap-allocated struct, so nothing is skipped or left indeterminate by longjmp.
#include <png.h>

#include <algorithm>
#include <cerrno>
#include <csetjmp>
#include <cstdio>
#include <cstring>
#include <memory>
#include <string_view>

#include "hfgrid/core/error.h"
#include "hfgrid/core/png_image.h"
#include "io_util.h"

namespace hfgrid {

namespace {

struct PngState {
  std::FILE* fp = nullptr;  ///< writing
  png_structp png = nullptr;
  png_infop info = nullptr;
  char message[256] = {};
  // reading: the file's bytes, the read position, the cell limit and the result
  std::string_view bytes;
  std::size_t pos = 0;
  Index max_cells = 0;
  Image image;
  std::vector<unsigned char> raster;  ///< one row, or every row of an interlaced image, as stored
  std::vector<png_bytep> rows;        ///< row pointers into `raster` (interlaced images)
};

extern "C" void hfgrid_png_error(png_structp png, png_const_charp msg) {
  auto* st = static_cast<PngState*>(png_get_error_ptr(png));
  std::snprintf(st->message, sizeof st->message, "%s", msg ? msg : "libpng error");
  png_longjmp(png, 1);
}

extern "C" void hfgrid_png_warning(png_structp, png_const_charp) {}

/// libpng's read callback over the file's bytes in memory (libpng-manual.txt, "Setting up
/// callback code"): a read past the end is an error, not a short read.
extern "C" void hfgrid_png_read(png_structp png, png_bytep out, png_size_t length) {
  auto* st = static_cast<PngState*>(png_get_io_ptr(png));
  if (length > st->bytes.size() - st->pos) png_error(png, "truncated file");
  std::memcpy(out, st->bytes.data() + st->pos, length);
  st->pos += length;
}

/// Unpacks one decoded row (8- or 16-bit big-endian samples) into the image's samples.
void store_row(Image& img, png_uint_32 y, const unsigned char* row, bool wide) {
  const std::size_t n = static_cast<std::size_t>(img.width) * static_cast<std::size_t>(img.channels);
  std::uint16_t* out = img.samples.data() + static_cast<std::size_t>(y) * n;
  if (wide) {
    for (std::size_t i = 0; i < n; ++i) out[i] = static_cast<std::uint16_t>(row[2 * i] << 8 | row[2 * i + 1]);
  } else {
    for (std::size_t i = 0; i < n; ++i) out[i] = row[i];
  }
}

/// Walks the chunk list (PNG spec, 5.3 "Chunk layout": a 4-byte big-endian length of at most
/// 2^31 - 1, a 4-byte type, the data, a 4-byte CRC) up to IEND and refuses a chunk whose length
/// runs past the end of the file, before libpng allocates a buffer of that length for it.
void check_chunk_lengths(std::string_view bytes, const std::string& path) {
  std::size_t pos = 8;
  while (pos + 12 <= bytes.size()) {
    const auto* p = reinterpret_cast<const unsigned char*>(bytes.data() + pos);
    const std::uint32_t length =
        std::uint32_t{p[0]} << 24 | std::uint32_t{p[1]} << 16 | std::uint32_t{p[2]} << 8 | p[3];
    const std::string type = io::quote(bytes.substr(pos + 4, 4));
    if (length > 0x7fffffffu || length > bytes.size() - pos - 12)
      throw InputError(where(path, 0,
                             "bad PNG: chunk " + type + " at byte " + std::to_string(pos) + " announces " +
                                 std::to_string(length) + " bytes, the file has " +
                                 std::to_string(bytes.size() - pos - 12) +
                                 " after its header: truncated or corrupt"));
    if (bytes.substr(pos + 4, 4) == "IEND") return;
    pos += 12 + length;
  }
}

/// Decodes st->bytes into st->image; false with st->message on error.
bool decode(PngState* st) {
  if (setjmp(png_jmpbuf(st->png))) return false;
  png_set_read_fn(st->png, st, hfgrid_png_read);
  // libpng refuses an IHDR above these before anything is allocated for the image; ancillary
  // chunks (text, ICC profiles) are bounded by the chunk allocation limit.
  const auto side_limit = static_cast<png_uint_32>(std::min<Index>(st->max_cells, 0x7fffffff));
  png_set_user_limits(st->png, side_limit, side_limit);
  png_set_chunk_malloc_max(st->png, 8u << 20);
  // The ancillary chunks a map does not need are skipped unread, so no text or profile is ever
  // inflated (libpng-manual.txt, "Unknown-chunk handling": a known chunk listed here is handled as
  // unknown, and PNG_HANDLE_CHUNK_NEVER discards it). tRNS is kept: it is the alpha channel.
  static constexpr png_byte kSkipped[] =
      "bKGD\0cHRM\0eXIf\0gAMA\0hIST\0iCCP\0iTXt\0oFFs\0pCAL\0pHYs\0"
      "sBIT\0sCAL\0sPLT\0sRGB\0tEXt\0tIME\0zTXt";
  png_set_keep_unknown_chunks(st->png, PNG_HANDLE_CHUNK_NEVER, nullptr, 0);
  png_set_keep_unknown_chunks(st->png, PNG_HANDLE_CHUNK_NEVER, kSkipped,
                              static_cast<int>(sizeof kSkipped / 5));
  png_read_info(st->png, st->info);
  const int color_type = png_get_color_type(st->png, st->info);
  const int depth = png_get_bit_depth(st->png, st->info);
  if (color_type == PNG_COLOR_TYPE_PALETTE) png_set_palette_to_rgb(st->png);
  if (color_type == PNG_COLOR_TYPE_GRAY && depth < 8) png_set_expand_gray_1_2_4_to_8(st->png);
  if (png_get_valid(st->png, st->info, PNG_INFO_tRNS)) png_set_tRNS_to_alpha(st->png);
  const int passes = png_set_interlace_handling(st->png);
  png_read_update_info(st->png, st->info);
  const png_uint_32 width = png_get_image_width(st->png, st->info);
  const png_uint_32 height = png_get_image_height(st->png, st->info);
  const auto cells = static_cast<unsigned long long>(width) * height;
  if (cells > static_cast<unsigned long long>(st->max_cells)) {
    std::snprintf(
        st->message, sizeof st->message,
        "image %lux%lu = %llu cells is more than the limit of %lld cells (raise it with --max-cells)",
        static_cast<unsigned long>(width), static_cast<unsigned long>(height), cells,
        static_cast<long long>(st->max_cells));
    return false;
  }
  const std::size_t rowbytes = png_get_rowbytes(st->png, st->info);
  // Deflate compresses at most 1032:1 (RFC 1951: a 258-byte match in as little as ~2 bits), so a
  // file too short for its announced size is corrupt; refuse it before allocating the raster.
  const double raw_bytes = (static_cast<double>(rowbytes) + 1.0) * height;
  if (raw_bytes > 1100.0 * static_cast<double>(st->bytes.size()) + 65536.0) {
    std::snprintf(st->message, sizeof st->message,
                  "image %lux%lu cannot be stored in %zu bytes: truncated or corrupt",
                  static_cast<unsigned long>(width), static_cast<unsigned long>(height), st->bytes.size());
    return false;
  }
  Image& img = st->image;
  img.width = width;
  img.height = height;
  img.channels = png_get_channels(st->png, st->info);
  const bool wide = png_get_bit_depth(st->png, st->info) == 16;
  img.max_value = wide ? 65535 : 255;
  img.samples.resize(static_cast<std::size_t>(cells) * static_cast<std::size_t>(img.channels));
  if (passes == 1) {
    // Row by row into the image: the only full-size buffer is the image itself.
    st->raster.resize(rowbytes);
    for (png_uint_32 y = 0; y < height; ++y) {
      png_read_row(st->png, st->raster.data(), nullptr);
      store_row(img, y, st->raster.data(), wide);
    }
  } else {
    // Adam7 passes revisit every row, so the stored rows are kept until the last pass.
    st->raster.resize(rowbytes * height);
    st->rows.resize(height);
    for (png_uint_32 y = 0; y < height; ++y) st->rows[y] = st->raster.data() + y * rowbytes;
    png_read_image(st->png, st->rows.data());
    for (png_uint_32 y = 0; y < height; ++y) store_row(img, y, st->rows[y], wide);
  }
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

Image read_png(const std::string& path, const InputLimits& limits) {
  const std::string bytes = io::read_file(path, limits.max_raster_file_bytes());
  if (bytes.size() < 8 || png_sig_cmp(reinterpret_cast<png_const_bytep>(bytes.data()), 0, 8) != 0)
    throw InputError(where(path, 0, "not a PNG file (bad signature)"));
  check_chunk_lengths(bytes, path);
  auto st = std::make_unique<PngState>();
  st->bytes = bytes;
  st->max_cells = limits.max_cells;
  st->png = png_create_read_struct(PNG_LIBPNG_VER_STRING, st.get(), hfgrid_png_error, hfgrid_png_warning);
  if (st->png) st->info = png_create_info_struct(st->png);
  bool ok = st->png && st->info;
  if (!ok) std::snprintf(st->message, sizeof st->message, "libpng initialisation failed");
  if (ok) ok = decode(st.get());
  png_destroy_read_struct(st->png ? &st->png : nullptr, st->info ? &st->info : nullptr, nullptr);
  if (!ok) throw InputError(where(path, 0, std::string("bad PNG: ") + st->message));
  return std::move(st->image);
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
