#pragma once
/** @file Plain, owning row-major images: the value type every stage passes along. */

#include <cstdint>
#include <vector>

#include "common/check.h"

namespace tandem {

/**
 * A row-major image of `channels` interleaved values of type T per pixel.
 * Cheap to move; copying copies the pixels. Resize() keeps the buffer when it is big enough,
 * so a caller that reuses an Image across frames does not page-fault per frame.
 */
template <typename T>
class Image {
 public:
  Image() = default;
  Image(int width, int height, int channels, T fill = T{}) {
    Resize(width, height, channels, fill);
  }

  /** Sets the size; contents are `fill`. Throws InvariantError for negative sizes. */
  void Resize(int width, int height, int channels, T fill = T{}) {
    TANDEM_DEMAND(width >= 0 && height >= 0 && channels > 0);
    width_ = width;
    height_ = height;
    channels_ = channels;
    data_.assign(static_cast<size_t>(width) * height * channels, fill);
  }
  /** Sets the size without touching the contents of a buffer that is already big enough. */
  void ResizeNoFill(int width, int height, int channels) {
    TANDEM_DEMAND(width >= 0 && height >= 0 && channels > 0);
    width_ = width;
    height_ = height;
    channels_ = channels;
    data_.resize(static_cast<size_t>(width) * height * channels);
  }

  int width() const { return width_; }
  int height() const { return height_; }
  int channels() const { return channels_; }
  bool empty() const { return data_.empty(); }
  size_t size() const { return data_.size(); }
  T* data() { return data_.data(); }
  const T* data() const { return data_.data(); }
  std::vector<T>& vector() { return data_; }
  const std::vector<T>& vector() const { return data_; }

  bool Contains(int u, int v) const { return u >= 0 && v >= 0 && u < width_ && v < height_; }
  /** Channel c of pixel (u, v): u is the column, v the row. Unchecked. */
  T& at(int u, int v, int c = 0) {
    return data_[(static_cast<size_t>(v) * width_ + u) * channels_ + c];
  }
  const T& at(int u, int v, int c = 0) const {
    return data_[(static_cast<size_t>(v) * width_ + u) * channels_ + c];
  }

 private:
  int width_ = 0;
  int height_ = 0;
  int channels_ = 1;
  std::vector<T> data_;
};

/** 8-bit color, 3 channels R, G, B. */
using ImageRgb8 = Image<uint8_t>;
/** Metric depth along the optical axis in meters, 1 channel; 0 means "no reading". */
using DepthImage = Image<float>;
/** Object labels, 1 channel; 0 is "no object" (background or nothing hit). */
using LabelImage = Image<uint16_t>;
/** 16-bit gray, 1 channel (e.g. depth in millimetres as in recorded PNGs). */
using ImageU16 = Image<uint16_t>;

}  // namespace tandem
