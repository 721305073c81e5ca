// The decoder for every other image format (BMP, TIFF, PPM/PGM, WebP, ...): OpenCV's
// imgcodecs. Kept in its own file so that only it includes OpenCV's headers (common is
// compiled into everything; third_party_notes/opencv.md).
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <stdexcept>

#include "common/image_io.h"

namespace tandem {

ImageRgb8 DecodeImageAnyFormat(const std::vector<uint8_t>& bytes) {
  if (bytes.empty()) throw std::runtime_error("DecodeImage: empty file");
  const cv::Mat raw(1, static_cast<int>(bytes.size()), CV_8UC1, const_cast<uint8_t*>(bytes.data()));
  cv::Mat bgr;
  try {
    bgr = cv::imdecode(raw, cv::IMREAD_COLOR);
  } catch (const cv::Exception& e) {
    throw std::runtime_error(std::string("DecodeImage: ") + e.what());
  }
  if (bgr.empty() || bgr.type() != CV_8UC3) {
    throw std::runtime_error(
        "DecodeImage: not an image in a format this build reads (PNG, JPEG, BMP, TIFF, PPM/PGM, "
        "WebP)");
  }
  ImageRgb8 rgb(bgr.cols, bgr.rows, 3);
  cv::Mat out(bgr.rows, bgr.cols, CV_8UC3, rgb.data());
  const int bgr_to_rgb[] = {0, 2, 1, 1, 2, 0};
  cv::mixChannels(&bgr, 1, &out, 1, bgr_to_rgb, 3);
  return rgb;
}

}  // namespace tandem
