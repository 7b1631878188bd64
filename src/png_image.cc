#include "hpn/png_image.h"

#include <png.h>

#include <cstdio>
#include <memory>
#include <string>

#include "hpn/atomic_file.h"
#include "hpn/error.h"
#include "hpn/internal/check.h"

namespace hpn {

namespace {

struct FileCloser {
  void operator()(std::FILE* f) const { std::fclose(f); }
};

void Encode(const std::filesystem::path& path, int height, int width, const std::vector<uint8_t>& rgb) {
  std::unique_ptr<std::FILE, FileCloser> file(std::fopen(path.c_str(), "wb"));
  if (!file) throw DatasetError(DatasetErrorKind::kIo, {path.string()}, "cannot open for writing");
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png != nullptr ? png_create_info_struct(png) : nullptr;
  if (png == nullptr || info == nullptr) {
    png_destroy_write_struct(&png, &info);
    throw DatasetError(DatasetErrorKind::kIo, {path.string()}, "libpng could not start");
  }
  // libpng reports errors by longjmp; nothing with a destructor lives between here and
  // the end of the writes.
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    throw DatasetError(DatasetErrorKind::kIo, {path.string()}, "libpng failed to write the image");
  }
  png_init_io(png, file.get());
  png_set_IHDR(png, info, width, height, 8, PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT,
               PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  for (int r = 0; r < height; ++r) {
    png_write_row(png, const_cast<png_bytep>(rgb.data() + static_cast<size_t>(r) * width * 3));
  }
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  // fclose's status too: buffered bytes are written there, and may not fit.
  if (std::fflush(file.get()) != 0 || std::fclose(file.release()) != 0) {
    throw DatasetError(DatasetErrorKind::kIo, {path.string()}, "write failed");
  }
}

}  // namespace

void WritePng(const std::filesystem::path& path, int height, int width, const std::vector<uint8_t>& rgb) {
  if (height < 1 || width < 1 || rgb.size() != static_cast<size_t>(height) * width * 3) {
    internal::ThrowInvalidArgument("WritePng", "rgb", "has " + std::to_string(rgb.size()) + " bytes, but a " +
                                                          std::to_string(height) + " x " + std::to_string(width) +
                                                          " RGB image needs height x width x 3.");
  }
  WriteFileAtomically(path, [&](const std::filesystem::path& temp) { Encode(temp, height, width, rgb); });
}

ImageGrid TileFrames(const std::vector<const std::vector<uint8_t>*>& frames, int frame_height, int frame_width,
                     int columns, int gap, uint8_t background) {
  if (frames.empty() || columns < 1 || gap < 0) {
    internal::ThrowInvalidArgument("TileFrames", "frames", "needs at least one frame, columns >= 1 and gap >= 0.");
  }
  const size_t frame_bytes = static_cast<size_t>(frame_height) * frame_width * 3;
  for (const auto* f : frames) {
    if (f == nullptr || f->size() != frame_bytes) {
      internal::ThrowInvalidArgument("TileFrames", "frames", "must all hold frame_height x frame_width x 3 bytes.");
    }
  }
  const int n = static_cast<int>(frames.size());
  const int rows = (n + columns - 1) / columns, cols = std::min(columns, n);
  ImageGrid grid;
  grid.height = rows * frame_height + (rows + 1) * gap;
  grid.width = cols * frame_width + (cols + 1) * gap;
  grid.rgb.assign(static_cast<size_t>(grid.height) * grid.width * 3, background);
  for (int i = 0; i < n; ++i) {
    const int top = gap + (i / columns) * (frame_height + gap), left = gap + (i % columns) * (frame_width + gap);
    for (int r = 0; r < frame_height; ++r) {
      std::copy_n(frames[i]->data() + static_cast<size_t>(r) * frame_width * 3, frame_width * 3,
                  grid.rgb.data() + (static_cast<size_t>(top + r) * grid.width + left) * 3);
    }
  }
  return grid;
}

}  // namespace hpn
