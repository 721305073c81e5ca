#pragma once
/**
 * @file Image encoding and decoding: PNG (libpng) and JPEG (libturbojpeg) on the live paths;
 * every other format (BMP, TIFF, PPM, ...) through OpenCV's imgcodecs for files read once.
 */

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "common/image.h"

namespace tandem {

/**
 * Encodes an 8-bit image of 1 (gray), 3 (RGB) or 4 (RGBA) channels as PNG.
 * `level` is zlib's 0..9 (1 is ~10x faster than 6 and fine for live use).
 * Throws std::invalid_argument for another channel count, std::runtime_error on a libpng error.
 */
std::vector<uint8_t> EncodePng(const Image<uint8_t>& image, int level = 1);
/** Encodes a 1-channel 16-bit image as a 16-bit gray PNG (big-endian samples, as PNG wants). */
std::vector<uint8_t> EncodePng16(const ImageU16& image, int level = 1);

/** Decodes an 8-bit PNG to gray, RGB or RGBA as stored (palette expanded to RGB). */
Image<uint8_t> DecodePng(const std::vector<uint8_t>& bytes);
/** Decodes a 16-bit 1-channel PNG. Throws std::runtime_error if it is not 16-bit gray. */
ImageU16 DecodePng16(const std::vector<uint8_t>& bytes);

/** Encodes RGB (3 channels) or gray as baseline JPEG; quality 1..100. Reuses no state. */
std::vector<uint8_t> EncodeJpeg(const Image<uint8_t>& image, int quality = 85);
/** Decodes a JPEG to 3-channel RGB. */
ImageRgb8 DecodeJpeg(const std::vector<uint8_t>& bytes);

/**
 * Decodes any format OpenCV's imgcodecs reads (BMP, TIFF, PPM/PGM, WebP, PNG, JPEG, ...) to
 * 3-channel 8-bit RGB. Throws std::runtime_error if the bytes are not such an image.
 */
ImageRgb8 DecodeImageAnyFormat(const std::vector<uint8_t>& bytes);

/**
 * Reads an image file (format by content, not by name) to 3-channel RGB; gray is expanded,
 * alpha dropped. PNG and JPEG by libpng / turbojpeg, anything else by DecodeImageAnyFormat.
 * Throws std::runtime_error naming the path.
 */
ImageRgb8 ReadColorImage(const std::filesystem::path& path);

/** Reads a whole file. Throws std::runtime_error naming the path if it cannot be read. */
std::vector<uint8_t> ReadFileBytes(const std::filesystem::path& path);
/**
 * Writes a whole file atomically (to a temporary beside it, then rename), so a reader never
 * sees half a file. Throws std::runtime_error naming the path on failure.
 */
void WriteFileBytes(const std::filesystem::path& path, const std::vector<uint8_t>& bytes);
void WriteFileText(const std::filesystem::path& path, const std::string& text);

}  // namespace tandem
