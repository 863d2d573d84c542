// libFuzzer target: hfgrid::read_pgm (host/core/src/image.cpp), binary (P5) and plain (P2) PGM,
// on arbitrary bytes. Expected outcomes: an Image, or InputError (image.h). Checked on success:
// one grey channel, maxval 1..65535, a positive size within the default cell limit
// (input_limits.h), one sample per pixel and none above maxval (pgm(5)), and write_pgm's file
// of it reads back sample for sample.
#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz_util.h"
#include "hfgrid/core/error.h"
#include "hfgrid/core/image.h"
#include "hfgrid/core/input_limits.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace hfgrid;
  const std::string path = fuzz::write_input("input.pgm", data, size);
  Image img;
  try {
    img = read_pgm(path);
  } catch (const InputError&) {
    return 0;
  }
  fuzz::check(img.channels == 1, "a PGM is one grey channel");
  fuzz::check(img.max_value >= 1 && img.max_value <= 65535, "maxval is 1..65535");
  fuzz::check(img.width >= 1 && img.height >= 1 && img.width * img.height <= default_input_limits().max_cells,
              "a positive size within the default cell limit");
  fuzz::check(img.samples.size() == static_cast<std::size_t>(img.width * img.height), "one sample a pixel");
  for (std::uint16_t v : img.samples) fuzz::check(v <= img.max_value, "no sample above maxval");
  if (img.width * img.height > fuzz::kRoundTripMaxCells) return 0;
  const std::string again = fuzz::temp_path("roundtrip.pgm");
  write_pgm(again, img);
  const Image back = read_pgm(again);
  fuzz::check(back.width == img.width && back.height == img.height && back.channels == 1 &&
                  back.max_value == img.max_value && back.samples == img.samples,
              "write_pgm + read_pgm is the identity");
  return 0;
}
