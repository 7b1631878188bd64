// hpn/png_image.h: RGB frames to PNG files (libpng), for the reports' image figures.
//
//   hpn::WritePng("frames.png", height, width, rgb);   // rgb: height x width x 3, top row first
//
// Written through AtomicFile: a failed write leaves the target as it was.
#ifndef HPN_PNG_IMAGE_H_
#define HPN_PNG_IMAGE_H_

#include <cstdint>
#include <filesystem>
#include <vector>

namespace hpn {

// Throws std::invalid_argument when rgb does not hold height x width x 3 bytes, and
// DatasetError (kIo) when the file cannot be written.
void WritePng(const std::filesystem::path& path, int height, int width, const std::vector<uint8_t>& rgb);

// Frames of equal size tiled into one image, `columns` per row, `gap` pixels of
// `background` between them (rows of frames top to bottom): a grid figure.
struct ImageGrid {
  int height = 0, width = 0;
  std::vector<uint8_t> rgb;
};
ImageGrid TileFrames(const std::vector<const std::vector<uint8_t>*>& frames, int frame_height, int frame_width,
                     int columns, int gap = 2, uint8_t background = 255);

}  // namespace hpn

#endif  // HPN_PNG_IMAGE_H_
