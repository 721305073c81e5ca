#include "common/image_io.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "../test_utilities/temp_dir.h"

namespace tandem {
namespace {

ImageRgb8 Gradient(int w, int h) {
  ImageRgb8 img(w, h, 3);
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      img.at(u, v, 0) = static_cast<uint8_t>(u * 255 / (w - 1));
      img.at(u, v, 1) = static_cast<uint8_t>(v * 255 / (h - 1));
      img.at(u, v, 2) = 77;
    }
  }
  return img;
}

TEST(ImageIo, PngRoundTripIsLossless) {
  const ImageRgb8 img = Gradient(33, 17);
  for (int level : {0, 1, 6, 9}) {
    const ImageRgb8 back = DecodePng(EncodePng(img, level));
    ASSERT_EQ(back.width(), 33);
    ASSERT_EQ(back.height(), 17);
    ASSERT_EQ(back.channels(), 3);
    EXPECT_EQ(back.vector(), img.vector()) << "level " << level;
  }
}

TEST(ImageIo, Png16RoundTripKeepsMillimetres) {
  ImageU16 depth(5, 3, 1);
  depth.at(0, 0) = 0;
  depth.at(1, 0) = 1;
  depth.at(2, 0) = 750;
  depth.at(3, 0) = 65535;
  depth.at(4, 2) = 4095;
  const std::vector<uint8_t> png = EncodePng16(depth);
  // PNG stores 16-bit samples big-endian: the first row's second sample is 00 01.
  const ImageU16 back = DecodePng16(png);
  EXPECT_EQ(back.vector(), depth.vector());
  // An 8-bit PNG is not accepted as 16-bit depth.
  EXPECT_THROW(DecodePng16(EncodePng(Gradient(4, 4))), std::runtime_error);
}

TEST(ImageIo, JpegRoundTripIsClose) {
  const ImageRgb8 img = Gradient(64, 48);
  const std::vector<uint8_t> jpg = EncodeJpeg(img, 95);
  ASSERT_GT(jpg.size(), 100u);
  EXPECT_EQ(jpg[0], 0xFF);
  EXPECT_EQ(jpg[1], 0xD8);
  const ImageRgb8 back = DecodeJpeg(jpg);
  ASSERT_EQ(back.width(), 64);
  double err = 0;
  for (size_t i = 0; i < img.size(); ++i)
    err += std::abs(int(img.vector()[i]) - int(back.vector()[i]));
  EXPECT_LT(err / img.size(), 3.0);  // mean absolute error in gray levels at quality 95
}

TEST(ImageIo, BadDataIsAnError) {
  EXPECT_THROW(DecodePng({1, 2, 3}), std::runtime_error);
  std::vector<uint8_t> truncated = EncodePng(Gradient(32, 32));
  truncated.resize(truncated.size() / 2);
  try {
    DecodePng(truncated);
    FAIL() << "truncated PNG decoded";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("truncated"), std::string::npos) << e.what();
  }
  EXPECT_THROW(DecodeJpeg({0xFF, 0xD8, 0}), std::runtime_error);
  EXPECT_THROW(EncodePng(Image<uint8_t>(4, 4, 2)), std::invalid_argument);
}

TEST(ImageIo, FilesAreWrittenWholeAndReadBack) {
  const auto dir = tandem::testing::UniqueTempDir("image_io_test");
  const auto path = dir / "g.png";
  WriteFileBytes(path, EncodePng(Gradient(8, 8)));
  EXPECT_EQ(ReadColorImage(path).vector(), Gradient(8, 8).vector());
  EXPECT_THROW(ReadFileBytes(dir / "missing.png"), std::runtime_error);
  try {
    ReadColorImage(dir / "missing.png");
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("missing.png"), std::string::npos);
  }
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace tandem
