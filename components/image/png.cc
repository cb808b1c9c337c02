#include "devre/image/png.h"

#include <png.h>

#include <cerrno>
#include <csetjmp>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

namespace devre::image {
namespace {

// libpng reports errors through a callback that must not return; it long-jumps back to the
// setjmp in decode()/encode(). Those two functions create no object with a destructor between
// their setjmp and the last libpng call, so the jump skips nothing; everything with a destructor
// lives in the callers' frames.
constexpr std::size_t kMessageSize = 256;

void on_error(png_structp png, png_const_charp message) {
  auto* text = static_cast<char*>(png_get_error_ptr(png));
  std::snprintf(text, kMessageSize, "%s", message);
  png_longjmp(png, 1);
}

void on_warning(png_structp, png_const_charp) {}

bool decode(png_structp png, png_infop info, std::FILE* file, cv::Mat* image, std::vector<png_bytep>* rows) {
  if (setjmp(png_jmpbuf(png))) return false;
  png_init_io(png, file);
  png_set_sig_bytes(png, 8);
  png_read_info(png, info);
  const int color = png_get_color_type(png, info);
  const int bits = png_get_bit_depth(png, info);
  if (color == PNG_COLOR_TYPE_PALETTE) png_set_palette_to_rgb(png);
  if (color == PNG_COLOR_TYPE_GRAY && bits < 8) png_set_expand_gray_1_2_4_to_8(png);
  if (png_get_valid(png, info, PNG_INFO_tRNS)) png_set_tRNS_to_alpha(png);
  if (bits == 16) png_set_swap(png);  // PNG stores 16-bit samples big-endian
  png_set_bgr(png);
  png_set_interlace_handling(png);
  png_read_update_info(png, info);
  const int channels = png_get_channels(png, info);
  const int depth = png_get_bit_depth(png, info) == 16 ? CV_16U : CV_8U;
  const auto height = png_get_image_height(png, info);
  const auto width = png_get_image_width(png, info);
  image->create(static_cast<int>(height), static_cast<int>(width), CV_MAKETYPE(depth, channels));
  rows->resize(height);
  for (png_uint_32 r = 0; r < height; ++r) (*rows)[r] = image->ptr<png_byte>(static_cast<int>(r));
  png_read_image(png, rows->data());
  png_read_end(png, nullptr);
  return true;
}

bool encode(png_structp png, png_infop info, std::FILE* file, const cv::Mat& image, std::vector<png_bytep>* rows) {
  if (setjmp(png_jmpbuf(png))) return false;
  png_init_io(png, file);
  static constexpr int kColor[] = {PNG_COLOR_TYPE_GRAY, PNG_COLOR_TYPE_GRAY_ALPHA, PNG_COLOR_TYPE_RGB,
                                   PNG_COLOR_TYPE_RGB_ALPHA};
  const int bits = image.depth() == CV_16U ? 16 : 8;
  png_set_IHDR(png, info, static_cast<png_uint_32>(image.cols), static_cast<png_uint_32>(image.rows), bits,
               kColor[image.channels() - 1], PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT,
               PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  if (bits == 16) png_set_swap(png);
  if (image.channels() >= 3) png_set_bgr(png);
  for (int r = 0; r < image.rows; ++r) (*rows)[static_cast<std::size_t>(r)] = const_cast<png_bytep>(image.ptr<png_byte>(r));
  png_write_image(png, rows->data());
  png_write_end(png, nullptr);
  return true;
}

struct File {
  std::FILE* f = nullptr;
  ~File() {
    if (f != nullptr) std::fclose(f);
  }
};

}  // namespace

cv::Mat read_png(const std::filesystem::path& path) {
  File file{std::fopen(path.c_str(), "rb")};
  if (file.f == nullptr) throw PngError(path.string() + ": " + std::strerror(errno));
  png_byte signature[8] = {};
  if (std::fread(signature, 1, sizeof signature, file.f) != sizeof signature ||
      png_sig_cmp(signature, 0, sizeof signature) != 0) {
    throw PngError(path.string() + ": not a PNG file");
  }
  char message[kMessageSize] = "";
  png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, message, on_error, on_warning);
  if (png == nullptr) throw PngError(path.string() + ": out of memory");
  png_infop info = png_create_info_struct(png);
  cv::Mat image;
  std::vector<png_bytep> rows;
  const bool ok = info != nullptr && decode(png, info, file.f, &image, &rows);
  png_destroy_read_struct(&png, info != nullptr ? &info : nullptr, nullptr);
  if (!ok) throw PngError(path.string() + ": corrupt PNG (" + (message[0] != 0 ? message : "out of memory") + ")");
  return image;
}

void write_png(const std::filesystem::path& path, const cv::Mat& image) {
  if (image.empty() || (image.depth() != CV_8U && image.depth() != CV_16U) || image.channels() > 4) {
    throw std::invalid_argument("write_png " + path.string() + ": need a non-empty 8 or 16 bit image with 1 to 4 channels");
  }
  File file{std::fopen(path.c_str(), "wb")};
  if (file.f == nullptr) throw PngError(path.string() + ": " + std::strerror(errno));
  char message[kMessageSize] = "";
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, message, on_error, on_warning);
  if (png == nullptr) throw PngError(path.string() + ": out of memory");
  png_infop info = png_create_info_struct(png);
  std::vector<png_bytep> rows(static_cast<std::size_t>(image.rows));
  const bool ok = info != nullptr && encode(png, info, file.f, image, &rows);
  png_destroy_write_struct(&png, info != nullptr ? &info : nullptr);
  const bool closed = std::fclose(file.f) == 0;
  file.f = nullptr;
  if (!ok) throw PngError(path.string() + ": cannot write PNG (" + (message[0] != 0 ? message : "out of memory") + ")");
  if (!closed) throw PngError(path.string() + ": " + std::strerror(errno));
}

}  // namespace devre::image
