// The PFM reader (the project's own image decoder) through readImage.
#include <cstddef>
#include <cstdint>

#include "engine/image_io.h"
#include "fuzz_input_folder.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  (void)penumbra::readImage(penumbra::fuzz::writeInput("image.pfm", data, size));
  return 0;
}
