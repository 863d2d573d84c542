// libFuzzer target: hfgrid::read_png (host/core/src/png_image.cpp, over libpng) on arbitrary
// bytes. Expected outcomes: an Image, or InputError (png_image.h). Checked on success: 1..4
// channels of 8 or 16 bits (max_value 255 or 65535: palettes and low-bit grey are expanded), a
// positive size within the default cell limit (input_limits.h), one sample per pixel and
// channel, none above max_value, and write_png's file of it reads back sample for sample.
#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz_util.h"
#include "hfgrid/core/error.h"
#include "hfgrid/core/input_limits.h"
#include "hfgrid/core/png_image.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace hfgrid;
  const std::string path = fuzz::write_input("input.png", data, size);
  Image img;
  try {
    img = read_png(path);
  } catch (const InputError&) {
    return 0;
  }
  fuzz::check(img.channels >= 1 && img.channels <= 4, "1 to 4 channels");
  fuzz::check(img.max_value == 255 || img.max_value == 65535, "8- or 16-bit samples");
  fuzz::check(img.width >= 1 && img.height >= 1 && img.width * img.height <= default_input_limits().max_cells,
              "a positive size within the default cell limit");
  fuzz::check(img.samples.size() == static_cast<std::size_t>(img.width * img.height * img.channels),
              "one sample a pixel and channel");
  for (std::uint16_t v : img.samples) fuzz::check(v <= img.max_value, "no sample above max_value");
  if (img.width * img.height > fuzz::kRoundTripMaxCells) return 0;
  const std::string again = fuzz::temp_path("roundtrip.png");
  write_png(again, img);
  const Image back = read_png(again);
  fuzz::check(back.width == img.width && back.height == img.height && back.channels == img.channels &&
                  back.max_value == img.max_value && back.samples == img.samples,
              "write_png + read_png is the identity");
  return 0;
}
