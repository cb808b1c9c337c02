#pragma once
// PNG files read and written with libpng directly.
//
// OpenCV's codec module (opencv_imgcodecs) drags in about 120 shared libraries (GDAL, DICOM,
// HEIF, OpenEXR...) that every devre process would load and relocate at start-up for nothing:
// DEVRE only ever reads and writes PNG (world height maps, figures, local maps).
#include <filesystem>
#include <stdexcept>

#include <opencv2/core.hpp>

namespace devre::image {

// A file that cannot be opened, is not a PNG, or is corrupt. what() names the file.
class PngError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Reads a PNG as it is stored: 8 or 16 bit per sample; 1 (gray), 2 (gray + alpha), 3 (BGR) or
// 4 (BGRA) channels, like cv::imread with IMREAD_UNCHANGED. Palettes become BGR, transparency
// chunks an alpha channel, gray below 8 bits is widened to 8. Throws PngError.
cv::Mat read_png(const std::filesystem::path& path);

// Writes an 8 or 16 bit image with 1, 2, 3 (BGR) or 4 (BGRA) channels. The same image always
// gives the same bytes. Throws PngError (and std::invalid_argument for an unsupported type).
void write_png(const std::filesystem::path& path, const cv::Mat& image);

}  // namespace devre::image
