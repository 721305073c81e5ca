#include "common/image_io.h"

#include <png.h>
#include <turbojpeg.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <memory>
#include <stdexcept>

namespace tandem {
namespace {

// libpng reports errors by longjmp; C++ exceptions must not unwind through its C frames, so
// each entry point sets a jump target and throws only after libpng has returned to it.
struct PngWriteState {
  std::vector<uint8_t>* out;
};

void PngWrite(png_structp png, png_bytep data, png_size_t length) {
  auto* state = static_cast<PngWriteState*>(png_get_io_ptr(png));
  state->out->insert(state->out->end(), data, data + length);
}
void PngFlush(png_structp) {}

int PngColorType(int channels) {
  switch (channels) {
    case 1:
      return PNG_COLOR_TYPE_GRAY;
    case 3:
      return PNG_COLOR_TYPE_RGB;
    case 4:
      return PNG_COLOR_TYPE_RGBA;
    default:
      throw std::invalid_argument("EncodePng: channels must be 1, 3 or 4, got " +
                                  std::to_string(channels));
  }
}

std::vector<uint8_t> EncodePngRaw(const uint8_t* pixels, int width, int height, int channels,
                                  int bit_depth, int level) {
  const int color_type = PngColorType(channels);
  if (width <= 0 || height <= 0) throw std::invalid_argument("EncodePng: empty image");
  std::vector<uint8_t> out;
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  if (png == nullptr) throw std::runtime_error("libpng: png_create_write_struct failed");
  png_infop info = png_create_info_struct(png);
  if (info == nullptr || setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    throw std::runtime_error("libpng: encoding failed");
  }
  PngWriteState state{&out};
  png_set_write_fn(png, &state, PngWrite, PngFlush);
  png_set_compression_level(png, level);
  // Filtering costs more than it saves on rendered images at low levels.
  if (level <= 2) png_set_filter(png, 0, PNG_FILTER_NONE | PNG_FILTER_SUB);
  png_set_IHDR(png, info, width, height, bit_depth, color_type, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  if (bit_depth == 16) png_set_swap(png);  // our samples are little-endian in memory
  const size_t stride = static_cast<size_t>(width) * channels * (bit_depth / 8);
  for (int v = 0; v < height; ++v) {
    png_write_row(png, const_cast<png_bytep>(pixels + v * stride));
  }
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  return out;
}

struct PngReadState {
  const std::vector<uint8_t>* in;
  size_t offset;
};

void PngRead(png_structp png, png_bytep data, png_size_t length) {
  auto* state = static_cast<PngReadState*>(png_get_io_ptr(png));
  if (state->offset + length > state->in->size()) {
    png_error(png, "truncated PNG data");
  }
  std::memcpy(data, state->in->data() + state->offset, length);
  state->offset += length;
}

// libpng's error callback: keeps the message (instead of printing it) and jumps back.
struct PngError {
  char message[200] = "";
};
void PngOnError(png_structp png, png_const_charp message) {
  auto* err = static_cast<PngError*>(png_get_error_ptr(png));
  std::snprintf(err->message, sizeof err->message, "%s", message);
  png_longjmp(png, 1);
}
void PngOnWarning(png_structp, png_const_charp) {}

// Reads the image rows; false if libpng reported an error. Only trivially destructible
// locals live between the setjmp and libpng's longjmp.
bool PngReadRows(png_structp png, png_infop info, png_bytep* rows) {
  if (setjmp(png_jmpbuf(png))) return false;
  png_read_image(png, rows);
  png_read_end(png, info);
  return true;
}

// Decodes to 8-bit (want16 = false) or 16-bit gray (want16 = true).
template <typename T>
Image<T> DecodePngRaw(const std::vector<uint8_t>& bytes, bool want16) {
  if (bytes.size() < 8 || png_sig_cmp(bytes.data(), 0, 8) != 0) {
    throw std::runtime_error("DecodePng: not a PNG (bad signature)");
  }
  PngError err;
  png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, &err, PngOnError, PngOnWarning);
  if (png == nullptr) throw std::runtime_error("libpng: png_create_read_struct failed");
  png_infop info = png_create_info_struct(png);
  Image<T> image;
  if (info == nullptr || setjmp(png_jmpbuf(png))) {
    png_destroy_read_struct(&png, &info, nullptr);
    throw std::runtime_error(std::string("DecodePng: corrupt PNG header: ") + err.message);
  }
  PngReadState state{&bytes, 0};
  png_set_read_fn(png, &state, PngRead);
  png_read_info(png, info);
  const int bit_depth = png_get_bit_depth(png, info);
  const int color_type = png_get_color_type(png, info);
  const int width = static_cast<int>(png_get_image_width(png, info));
  const int height = static_cast<int>(png_get_image_height(png, info));
  if (want16) {
    if (bit_depth != 16 || color_type != PNG_COLOR_TYPE_GRAY) {
      png_destroy_read_struct(&png, &info, nullptr);
      throw std::runtime_error("DecodePng16: expected 16-bit gray, got bit depth " +
                               std::to_string(bit_depth) + " color type " +
                               std::to_string(color_type));
    }
    png_set_swap(png);
  } else {
    if (bit_depth == 16) png_set_strip_16(png);
    if (color_type == PNG_COLOR_TYPE_PALETTE) png_set_palette_to_rgb(png);
    if (color_type == PNG_COLOR_TYPE_GRAY && bit_depth < 8) png_set_expand_gray_1_2_4_to_8(png);
    if (png_get_valid(png, info, PNG_INFO_tRNS)) png_set_tRNS_to_alpha(png);
  }
  png_read_update_info(png, info);
  const int channels = png_get_channels(png, info);
  image.ResizeNoFill(width, height, channels);
  std::vector<png_bytep> rows(height);
  const size_t stride = static_cast<size_t>(width) * channels;
  for (int v = 0; v < height; ++v) {
    rows[v] = reinterpret_cast<png_bytep>(image.data() + v * stride);
  }
  // rows and image were made after this function's setjmp, so a longjmp back to it would
  // skip their destructors: the pixel rows are read under a jump target of their own.
  const bool ok = PngReadRows(png, info, rows.data());
  png_destroy_read_struct(&png, &info, nullptr);
  if (!ok) throw std::runtime_error(std::string("DecodePng: corrupt PNG data: ") + err.message);
  return image;
}

struct TjDeleter {
  void operator()(void* handle) const { tjDestroy(handle); }
};
using TjHandle = std::unique_ptr<void, TjDeleter>;

}  // namespace

std::vector<uint8_t> EncodePng(const Image<uint8_t>& image, int level) {
  return EncodePngRaw(image.data(), image.width(), image.height(), image.channels(), 8, level);
}

std::vector<uint8_t> EncodePng16(const ImageU16& image, int level) {
  if (image.channels() != 1) throw std::invalid_argument("EncodePng16: needs 1 channel");
  return EncodePngRaw(reinterpret_cast<const uint8_t*>(image.data()), image.width(), image.height(),
                      1, 16, level);
}

Image<uint8_t> DecodePng(const std::vector<uint8_t>& bytes) {
  return DecodePngRaw<uint8_t>(bytes, false);
}

ImageU16 DecodePng16(const std::vector<uint8_t>& bytes) {
  return DecodePngRaw<uint16_t>(bytes, true);
}

std::vector<uint8_t> EncodeJpeg(const Image<uint8_t>& image, int quality) {
  if (image.channels() != 3 && image.channels() != 1) {
    throw std::invalid_argument("EncodeJpeg: channels must be 1 or 3");
  }
  if (quality < 1 || quality > 100) throw std::invalid_argument("EncodeJpeg: quality 1..100");
  TjHandle tj(tjInitCompress());
  if (!tj) throw std::runtime_error("turbojpeg: tjInitCompress failed");
  unsigned char* buf = nullptr;
  unsigned long size = 0;
  const int pf = image.channels() == 3 ? TJPF_RGB : TJPF_GRAY;
  const int subsamp = image.channels() == 3 ? TJSAMP_420 : TJSAMP_GRAY;
  if (tjCompress2(tj.get(), image.data(), image.width(), 0, image.height(), pf, &buf, &size,
                  subsamp, quality, TJFLAG_FASTDCT) != 0) {
    std::string err = tjGetErrorStr2(tj.get());
    tjFree(buf);
    throw std::runtime_error("turbojpeg: " + err);
  }
  std::vector<uint8_t> out(buf, buf + size);
  tjFree(buf);
  return out;
}

ImageRgb8 DecodeJpeg(const std::vector<uint8_t>& bytes) {
  TjHandle tj(tjInitDecompress());
  if (!tj) throw std::runtime_error("turbojpeg: tjInitDecompress failed");
  int width = 0, height = 0, subsamp = 0, colorspace = 0;
  if (tjDecompressHeader3(tj.get(), bytes.data(), bytes.size(), &width, &height, &subsamp,
                          &colorspace) != 0) {
    throw std::runtime_error(std::string("DecodeJpeg: ") + tjGetErrorStr2(tj.get()));
  }
  ImageRgb8 image(width, height, 3);
  if (tjDecompress2(tj.get(), bytes.data(), bytes.size(), image.data(), width, 0, height, TJPF_RGB,
                    0) != 0) {
    throw std::runtime_error(std::string("DecodeJpeg: ") + tjGetErrorStr2(tj.get()));
  }
  return image;
}

ImageRgb8 ReadColorImage(const std::filesystem::path& path) {
  const std::vector<uint8_t> bytes = ReadFileBytes(path);
  try {
    if (bytes.size() >= 3 && bytes[0] == 0xFF && bytes[1] == 0xD8) return DecodeJpeg(bytes);
    static constexpr uint8_t kPngMagic[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
    if (bytes.size() < 8 || !std::equal(kPngMagic, kPngMagic + 8, bytes.begin()))
      return DecodeImageAnyFormat(bytes);
    Image<uint8_t> img = DecodePng(bytes);
    if (img.channels() == 3) return img;
    ImageRgb8 rgb(img.width(), img.height(), 3);
    for (int v = 0; v < img.height(); ++v) {
      for (int u = 0; u < img.width(); ++u) {
        for (int c = 0; c < 3; ++c) {
          rgb.at(u, v, c) = img.channels() >= 3 ? img.at(u, v, c) : img.at(u, v, 0);
        }
      }
    }
    return rgb;
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(path.string() + ": " + e.what());
  }
}

std::vector<uint8_t> ReadFileBytes(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot open " + path.string() + " for reading");
  in.seekg(0, std::ios::end);
  const std::streamoff size = in.tellg();
  in.seekg(0);
  std::vector<uint8_t> bytes(static_cast<size_t>(size));
  if (size > 0 && !in.read(reinterpret_cast<char*>(bytes.data()), size)) {
    throw std::runtime_error("cannot read " + path.string());
  }
  return bytes;
}

void WriteFileBytes(const std::filesystem::path& path, const std::vector<uint8_t>& bytes) {
  const std::filesystem::path tmp = path.string() + ".tmp" + std::to_string(::getpid());
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw std::runtime_error("cannot open " + tmp.string() + " for writing");
    out.write(reinterpret_cast<const char*>(bytes.data()),
              static_cast<std::streamsize>(bytes.size()));
    if (!out) throw std::runtime_error("cannot write " + tmp.string());
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec)
    throw std::runtime_error("cannot rename " + tmp.string() + " to " + path.string() + ": " +
                             ec.message());
}

void WriteFileText(const std::filesystem::path& path, const std::string& text) {
  WriteFileBytes(path, std::vector<uint8_t>(text.begin(), text.end()));
}

}  // namespace tandem
