#pragma once
// Test speech: a phrase spoken by Debian's espeak-ng (its WAV file, 22050 Hz mono), for the
// voice tests and the voice routes' tests.

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

namespace tandem::testing {

/** espeak-ng's WAV of `text` in `voice` (en-us by default); empty when espeak-ng fails. */
inline std::string Speak(const std::string& text, const std::string& voice = "en-us") {
  const auto path = std::filesystem::temp_directory_path() /
                    ("tandem_espeak_" + std::to_string(::getpid()) + ".wav");
  // The text goes through a file, never the shell.
  const auto text_path = path.string() + ".txt";
  std::ofstream(text_path) << text;
  const std::string cmd =
      "espeak-ng -v " + voice + " -w '" + path.string() + "' -f '" + text_path + "' 2>/dev/null";
  if (std::system(cmd.c_str()) != 0) return {};
  std::ifstream in(path, std::ios::binary);
  std::string wav((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::filesystem::remove(path);
  std::filesystem::remove(text_path);
  return wav;
}

}  // namespace tandem::testing
