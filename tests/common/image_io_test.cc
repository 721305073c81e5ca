#include "common/image_io.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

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

// A binary PPM (P6) written by hand: the simplest of the formats libpng / turbojpeg do not read.
std::vector<uint8_t> Ppm(const ImageRgb8& img) {
  const std::string header =
      "P6\n" + std::to_string(img.width()) + " " + std::to_string(img.height()) + "\n255\n";
  std::vector<uint8_t> bytes(header.begin(), header.end());
  bytes.insert(bytes.end(), img.vector().begin(), img.vector().end());
  return bytes;
}

// A 24-bit BMP written by hand (BITMAPINFOHEADER, bottom-up rows of BGR padded to 4 bytes).
std::vector<uint8_t> Bmp(const ImageRgb8& img) {
  const int row = (3 * img.width() + 3) / 4 * 4;
  const uint32_t data = static_cast<uint32_t>(row * img.height());
  std::vector<uint8_t> b(54 + data, 0);
  auto put32 = [&](size_t at, uint32_t v) {
    for (int k = 0; k < 4; ++k) b[at + k] = static_cast<uint8_t>(v >> (8 * k));
  };
  b[0] = 'B', b[1] = 'M';
  put32(2, 54 + data);
  put32(10, 54);
  put32(14, 40);
  put32(18, static_cast<uint32_t>(img.width()));
  put32(22, static_cast<uint32_t>(img.height()));
  b[26] = 1;
  b[28] = 24;
  put32(34, data);
  for (int v = 0; v < img.height(); ++v) {
    uint8_t* out = &b[54 + static_cast<size_t>(img.height() - 1 - v) * row];
    for (int u = 0; u < img.width(); ++u) {
      for (int c = 0; c < 3; ++c) out[3 * u + c] = img.at(u, v, 2 - c);
    }
  }
  return b;
}

TEST(ImageIo, BmpAndPpmAreReadByContentWithTheirColorsInRgbOrder) {
  const auto dir = tandem::testing::UniqueTempDir("image_io_formats");
  const ImageRgb8 img = Gradient(13, 7);  // 39 bytes a row: BMP pads it to 40
  // The names lie about the format on purpose: the content decides.
  WriteFileBytes(dir / "a.bmp", Bmp(img));
  WriteFileBytes(dir / "b.png", Ppm(img));
  EXPECT_EQ(ReadColorImage(dir / "a.bmp").vector(), img.vector());
  EXPECT_EQ(ReadColorImage(dir / "b.png").vector(), img.vector());
  EXPECT_EQ(DecodeImageAnyFormat(EncodePng(img)).vector(), img.vector());
  // Not an image of any format: a clear error naming the file.
  WriteFileText(dir / "c.bmp", "BM but not a bitmap");
  try {
    ReadColorImage(dir / "c.bmp");
    FAIL() << "garbage decoded";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("c.bmp"), std::string::npos) << e.what();
  }
  EXPECT_THROW(DecodeImageAnyFormat({}), std::runtime_error);
  std::filesystem::remove_all(dir);
}

TEST(ImageIo, TheGrabCutBenchmarksBmpImagesRead) {
  const std::filesystem::path path =
      std::filesystem::path(TANDEM_SHARED_DATA_DIR) / "grabcut-msrc/images/banana2.bmp";
  if (!std::filesystem::exists(path)) GTEST_SKIP() << path << " is not here";
  const ImageRgb8 img = ReadColorImage(path);
  EXPECT_EQ(img.width(), 640);
  EXPECT_EQ(img.height(), 480);
  // Not one flat color: the decode produced the photograph.
  int lo = 255, hi = 0;
  for (uint8_t c : img.vector()) lo = std::min<int>(lo, c), hi = std::max<int>(hi, c);
  EXPECT_GT(hi - lo, 100);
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
