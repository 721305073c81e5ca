#pragma once
/** @file Test speech: a phrase spoken by espeak-ng (its WAV file, 22050 Hz mono). */

#include <string>

namespace tandem::voice::testing {

/** espeak-ng's WAV of `text` in `voice` (en-us by default); empty when espeak-ng fails. */
std::string Speak(const std::string& text, const std::string& voice = "en-us");

}  // namespace tandem::voice::testing
