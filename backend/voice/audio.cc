#include "voice/audio.h"

#include <samplerate.h>
#include <sndfile.h>

#include <algorithm>
#include <cmath>
#include <cstring>

namespace tandem::voice {
namespace {

/** libsndfile's virtual I/O over a block of memory: `bytes` to read, or `out` to write. */
struct MemoryFile {
  std::string_view bytes;
  std::string* out = nullptr;
  sf_count_t position = 0;
  std::string_view view() const { return out ? std::string_view(*out) : bytes; }
};

sf_count_t Length(void* user) {
  return static_cast<sf_count_t>(static_cast<MemoryFile*>(user)->view().size());
}

sf_count_t Seek(sf_count_t offset, int whence, void* user) {
  auto* f = static_cast<MemoryFile*>(user);
  const auto size = static_cast<sf_count_t>(f->view().size());
  sf_count_t to = offset;
  if (whence == SEEK_CUR) to = f->position + offset;
  if (whence == SEEK_END) to = size + offset;
  if (to < 0 || to > size) return -1;
  f->position = to;
  return to;
}

sf_count_t Read(void* out, sf_count_t count, void* user) {
  auto* f = static_cast<MemoryFile*>(user);
  const std::string_view v = f->view();
  const sf_count_t n =
      std::clamp<sf_count_t>(static_cast<sf_count_t>(v.size()) - f->position, 0, count);
  std::memcpy(out, v.data() + f->position, static_cast<size_t>(n));
  f->position += n;
  return n;
}

sf_count_t Write(const void* data, sf_count_t count, void* user) {
  auto* f = static_cast<MemoryFile*>(user);
  if (f->out == nullptr) return 0;
  const auto end = static_cast<size_t>(f->position + count);
  if (f->out->size() < end) f->out->resize(end);
  std::memcpy(f->out->data() + f->position, data, static_cast<size_t>(count));
  f->position += count;
  return count;
}

sf_count_t Tell(void* user) { return static_cast<MemoryFile*>(user)->position; }

std::optional<Audio> Fail(AudioError* error, const std::string& field, const std::string& why) {
  if (error) *error = {field, why};
  return std::nullopt;
}

/** Mono floats from interleaved frames. */
std::vector<float> MixDown(const std::vector<float>& interleaved, int channels) {
  std::vector<float> mono(interleaved.size() / static_cast<size_t>(channels));
  for (size_t i = 0; i < mono.size(); ++i) {
    float sum = 0;
    for (int c = 0; c < channels; ++c) sum += interleaved[i * static_cast<size_t>(channels) + c];
    mono[i] = sum / static_cast<float>(channels);
  }
  return mono;
}

std::vector<float> ResampleTo(const std::vector<float>& in, int from, int to) {
  if (from == to || in.empty()) return in;
  const double ratio = static_cast<double>(to) / from;
  std::vector<float> out(static_cast<size_t>(std::ceil(static_cast<double>(in.size()) * ratio)) +
                         16);
  SRC_DATA d{};
  d.data_in = in.data();
  d.input_frames = static_cast<long>(in.size());
  d.data_out = out.data();
  d.output_frames = static_cast<long>(out.size());
  d.src_ratio = ratio;
  d.end_of_input = 1;
  if (src_simple(&d, SRC_SINC_BEST_QUALITY, 1) != 0) return {};
  out.resize(static_cast<size_t>(d.output_frames_gen));
  return out;
}

}  // namespace

std::optional<Audio> DecodeAudio(std::string_view bytes, int rate, const AudioLimits& limits,
                                 AudioError* error) {
  MemoryFile file{bytes, nullptr, 0};
  SF_VIRTUAL_IO io{Length, Seek, Read, Write, Tell};
  SF_INFO info{};
  SNDFILE* sf = sf_open_virtual(&io, SFM_READ, &info, &file);
  if (sf == nullptr) {
    return Fail(error, "audio",
                std::string("not an audio file libsndfile reads (WAV, FLAC, Ogg): ") +
                    sf_strerror(nullptr));
  }
  struct Closer {
    SNDFILE* f;
    ~Closer() { sf_close(f); }
  } closer{sf};
  if (info.samplerate < limits.min_sample_rate || info.samplerate > limits.max_sample_rate) {
    return Fail(error, "sample_rate",
                "sample rate " + std::to_string(info.samplerate) + " Hz is outside " +
                    std::to_string(limits.min_sample_rate) + ".." +
                    std::to_string(limits.max_sample_rate) + " Hz");
  }
  if (info.channels < 1 || info.channels > limits.max_channels) {
    return Fail(error, "channels",
                std::to_string(info.channels) + " channels: 1.." +
                    std::to_string(limits.max_channels) + " are read");
  }
  const double seconds = static_cast<double>(info.frames) / info.samplerate;
  if (seconds > limits.max_seconds || seconds < limits.min_seconds) {
    return Fail(error, "duration",
                "the phrase lasts " + std::to_string(seconds) +
                    " s: " + std::to_string(limits.min_seconds) + ".." +
                    std::to_string(limits.max_seconds) + " s are decoded");
  }
  std::vector<float> frames(static_cast<size_t>(info.frames) * static_cast<size_t>(info.channels));
  const sf_count_t got = sf_readf_float(sf, frames.data(), info.frames);
  if (got <= 0) return Fail(error, "audio", "the file holds no samples it can read");
  frames.resize(static_cast<size_t>(got) * static_cast<size_t>(info.channels));
  const std::vector<float> mono = ResampleTo(MixDown(frames, info.channels), info.samplerate, rate);
  if (mono.empty()) return Fail(error, "audio", "resampling failed");
  Audio out;
  out.sample_rate = rate;
  out.samples.resize(mono.size());
  std::transform(mono.begin(), mono.end(), out.samples.begin(), [](float v) {
    return static_cast<int16_t>(std::lround(std::clamp(v, -1.0F, 1.0F) * 32767.0F));
  });
  return out;
}

std::string EncodeWav(const Audio& audio) {
  std::string out;
  MemoryFile file{{}, &out, 0};
  SF_VIRTUAL_IO io{Length, Seek, Read, Write, Tell};
  SF_INFO info{};
  info.samplerate = audio.sample_rate;
  info.channels = 1;
  info.format = SF_FORMAT_WAV | SF_FORMAT_PCM_16;
  SNDFILE* sf = sf_open_virtual(&io, SFM_WRITE, &info, &file);
  if (sf == nullptr) return {};
  sf_writef_short(sf, audio.samples.data(), static_cast<sf_count_t>(audio.samples.size()));
  sf_close(sf);
  return out;
}

}  // namespace tandem::voice
