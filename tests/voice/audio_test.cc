#include "voice/audio.h"

#include <gtest/gtest.h>

#include <cmath>

#include "../test_utilities/espeak.h"

namespace tandem::voice {
namespace {

Audio Tone(int rate, double seconds, double hz) {
  Audio a;
  a.sample_rate = rate;
  a.samples.resize(static_cast<size_t>(rate * seconds));
  for (size_t i = 0; i < a.samples.size(); ++i) {
    a.samples[i] = static_cast<int16_t>(8000 * std::sin(2 * M_PI * hz * i / rate));
  }
  return a;
}

TEST(DecodeAudio, ReadsEspeakAndResamplesTo16kHz) {
  const std::string wav = testing::Speak("back row red bottle");
  ASSERT_FALSE(wav.empty()) << "espeak-ng is not installed (./tandem.sh install)";
  AudioError error;
  const auto a = DecodeAudio(wav, 16000, {}, &error);
  ASSERT_TRUE(a) << error.message;
  EXPECT_EQ(a->sample_rate, 16000);
  // espeak-ng writes 22050 Hz: the length scales by 16000 / 22050.
  const auto frames22k = static_cast<double>(wav.size() - 44) / 2;
  EXPECT_NEAR(static_cast<double>(a->samples.size()), frames22k * 16000 / 22050, 20);
  EXPECT_GT(a->seconds(), 0.8);
}

TEST(DecodeAudio, KeepsATonesPitchThroughResampling) {
  const auto in = Tone(44100, 1.0, 440);
  AudioError error;
  const auto a = DecodeAudio(EncodeWav(in), 16000, {}, &error);
  ASSERT_TRUE(a) << error.message;
  // Zero crossings of a 440 Hz tone over 1 s: 880.
  int crossings = 0;
  for (size_t i = 1; i < a->samples.size(); ++i) {
    if ((a->samples[i - 1] < 0) != (a->samples[i] < 0)) ++crossings;
  }
  EXPECT_NEAR(crossings, 880, 4);
}

TEST(DecodeAudio, RoundTripsA16kHzWavUnchanged) {
  const auto in = Tone(16000, 0.5, 300);
  const auto a = DecodeAudio(EncodeWav(in), 16000, {}, nullptr);
  ASSERT_TRUE(a);
  EXPECT_EQ(a->samples, in.samples);
}

TEST(DecodeAudio, RefusesWhatIsNotAudioNamingTheField) {
  AudioError error;
  EXPECT_FALSE(DecodeAudio("this is not a wav file at all", 16000, {}, &error));
  EXPECT_EQ(error.field, "audio");
  EXPECT_FALSE(DecodeAudio("", 16000, {}, &error));
  EXPECT_EQ(error.field, "audio");
  // A truncated header.
  const std::string wav = EncodeWav(Tone(16000, 0.5, 300));
  EXPECT_FALSE(DecodeAudio(wav.substr(0, 20), 16000, {}, &error));
  EXPECT_EQ(error.field, "audio");
}

TEST(DecodeAudio, RefusesPhrasesTooLongOrTooShort) {
  AudioError error;
  AudioLimits limits;
  limits.max_seconds = 2;
  EXPECT_FALSE(DecodeAudio(EncodeWav(Tone(16000, 3, 300)), 16000, limits, &error));
  EXPECT_EQ(error.field, "duration");
  EXPECT_NE(error.message.find("2.0"), std::string::npos) << error.message;
  EXPECT_FALSE(DecodeAudio(EncodeWav(Tone(16000, 0.05, 300)), 16000, limits, &error));
  EXPECT_EQ(error.field, "duration");
}

TEST(DecodeAudio, RefusesSampleRatesOutsideTheLimits) {
  AudioError error;
  EXPECT_FALSE(DecodeAudio(EncodeWav(Tone(4000, 1, 300)), 16000, {}, &error));
  EXPECT_EQ(error.field, "sample_rate");
}

}  // namespace
}  // namespace tandem::voice
