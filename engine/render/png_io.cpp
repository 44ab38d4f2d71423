// PNG through libpng with fixed settings (no time or text chunks, fixed compression), so the
// same image always gives the same bytes.
#include <png.h>

#include <csetjmp>
#include <cstdio>
#include <cstring>
#include <memory>

#include "common/atomic_file.h"
#include "common/error.h"
#include "render/renderer.h"

namespace clampsim::render {
namespace {
struct FileCloser {
  void operator()(std::FILE* f) const { std::fclose(f); }
};

// Encodes the image into `file`; `path` names the target in messages.
void EncodePng(const Image& image, const std::string& file, const std::string& path) {
  std::unique_ptr<std::FILE, FileCloser> f(std::fopen(file.c_str(), "wb"));
  if (!f) throw Error("png: cannot write '" + path + "'");
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (!png || !info) {
    png_destroy_write_struct(&png, &info);
    throw Error("png: out of memory writing '" + path + "'");
  }
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    throw Error("png: failed writing '" + path + "'");
  }
  png_init_io(png, f.get());
  png_set_compression_level(png, 6);
  png_set_IHDR(png, info, image.width, image.height, 8, PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  for (int y = 0; y < image.height; ++y)
    png_write_row(png, image.rgb.data() + static_cast<size_t>(y) * image.width * 3);
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  if (std::fflush(f.get()) != 0) throw Error("png: failed writing '" + path + "'");
}

}  // namespace

void WritePng(const Image& image, const std::string& path) {
  if (image.width <= 0 || image.height <= 0 ||
      image.rgb.size() != static_cast<size_t>(image.width) * image.height * 3)
    throw Error("png: image '" + path + "' has an inconsistent size");
  // Through a temporary file: a failed write never leaves a broken PNG or removes an old one.
  // The folder must exist (`clampsim render` creates its --out folder itself).
  const std::string temporary = TemporaryPathFor(path);
  try {
    EncodePng(image, temporary, path);
  } catch (...) {
    std::remove(temporary.c_str());
    throw;
  }
  CommitTemporary(temporary, path, "png");
}

Image ReadPng(const std::string& path) {
  png_image p;
  std::memset(&p, 0, sizeof p);
  p.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_file(&p, path.c_str()))
    throw Error("png: cannot read '" + path + "'");
  p.format = PNG_FORMAT_RGB;
  Image img;
  img.width = static_cast<int>(p.width);
  img.height = static_cast<int>(p.height);
  img.rgb.resize(PNG_IMAGE_SIZE(p));
  if (!png_image_finish_read(&p, nullptr, img.rgb.data(), 0, nullptr)) {
    png_image_free(&p);
    throw Error("png: cannot decode '" + path + "'");
  }
  return img;
}

}  // namespace clampsim::render
