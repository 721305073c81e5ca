#pragma once
/**
 * @file The operator's recorded phrase as the recognizer takes it: any audio file libsndfile
 * reads (WAV of 8/16/24/32-bit integer or float samples, FLAC, Ogg), mixed down to mono and
 * resampled (libsamplerate) to the acoustic model's rate. Plain values; the libraries stay in
 * audio.cc.
 */

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace tandem::voice {

/** Mono 16-bit samples at `sample_rate`. */
struct Audio {
  int sample_rate = 0;
  std::vector<int16_t> samples;
  double seconds() const {
    return sample_rate > 0 ? static_cast<double>(samples.size()) / sample_rate : 0.0;
  }
};

/** What DecodeAudio accepts. */
struct AudioLimits {
  /** A phrase longer than this is not a command (push-to-talk held down), s. (0, 60]. */
  double max_seconds = 15.0;
  /** Shorter than this holds no word, s. */
  double min_seconds = 0.2;
  int min_sample_rate = 8000, max_sample_rate = 192000;
  int max_channels = 8;
};

/** Why DecodeAudio refused: `field` is "audio" (unreadable), "sample_rate", "channels" or
 * "duration"; `limit` the bound it broke, for the HTTP error body. */
struct AudioError {
  std::string field;
  std::string message;
};

/**
 * Reads an audio file held in memory and returns it as mono 16-bit at `rate` Hz (channels
 * averaged; resampled with libsamplerate's best sinc converter when the file's rate differs).
 * nullopt and *error for anything that is not audio or is outside `limits`.
 */
std::optional<Audio> DecodeAudio(std::string_view bytes, int rate, const AudioLimits& limits,
                                 AudioError* error);

/** A 16-bit PCM mono WAV file of `audio` (what the page uploads; tests write espeak-ng's). */
std::string EncodeWav(const Audio& audio);

}  // namespace tandem::voice
