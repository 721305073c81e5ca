// `tandem voice`: one phrase decoded against a table's grammar (paper 002, section 5.2).
#include <cstdio>
#include <fstream>
#include <iterator>
#include <sstream>

#include "app/cli_args.h"
#include "app/commands.h"
#include "app/segment_inputs.h"
#include "app/voice_routes.h"
#include "perception/table_scene.h"
#include "voice/audio.h"
#include "voice/recognizer.h"

namespace tandem::app {

const char* const kVoiceUsage =
    "tandem voice --audio FILE [--snapshot DIR | --words ROWS/COLORS/KINDS]\n"
    "Decodes one spoken phrase (WAV, FLAC or Ogg at any rate; espeak-ng -w makes one) with\n"
    "pocketsphinx against the command grammar of a table: its rows, colors and kinds, from\n"
    "the table of --snapshot DIR (as `tandem table` finds it), or as --words lists them\n"
    "(\"front,back/red,blue/box,bottle\"; default: both rows, every color name, box and\n"
    "bottle). Prints JSON: phrase, accepted (false: outside the grammar, with reason),\n"
    "words with times, command (kind, target, behind, strategy) and, with --snapshot, the\n"
    "objects it selects. Exit 0 accepted, 1 refused or unreadable audio, 2 for bad options.";

namespace {

std::vector<std::string> SplitList(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream in(text);
  for (std::string w; std::getline(in, w, ',');) {
    if (!w.empty()) out.push_back(w);
  }
  return out;
}

voice::CommandVocabulary ParseWords(const std::string& text) {
  std::vector<std::string> parts;
  std::stringstream in(text);
  for (std::string p; std::getline(in, p, '/');) parts.push_back(p);
  if (parts.size() != 3) {
    throw UsageError("--words: give ROWS/COLORS/KINDS, e.g. front,back/red,blue/box,bottle");
  }
  return {SplitList(parts[0]), SplitList(parts[1]), SplitList(parts[2])};
}

}  // namespace

int RunVoiceCommand(const std::vector<std::string>& argv) {
  CliArgs args;
  args.Option("audio").Option("snapshot").Option("words");
  args.Parse(argv);
  if (!args.positional().empty()) {
    throw UsageError("unexpected argument '" + args.positional()[0] + "'");
  }
  if (!args.Has("audio")) throw UsageError("--audio FILE is required");
  if (args.Has("snapshot") && args.Has("words")) {
    throw UsageError("give --snapshot or --words, not both");
  }
  std::ifstream in(*args.Get("audio"), std::ios::binary);
  if (!in) throw std::runtime_error("--audio: cannot read '" + *args.Get("audio") + "'");
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());

  perception::TableScene scene;
  voice::CommandVocabulary words{{"front", "back"}, perception::ColorNames(), {"box", "bottle"}};
  if (args.Has("words")) words = ParseWords(*args.Get("words"));
  if (args.Has("snapshot")) {
    const Snapshot frame = LoadSegmentInputs(args, /*rect_required=*/false).frame;
    scene = perception::AnalyseTable(frame, frame.source == "sim", {});
    words = VocabularyOf(scene);
  }
  std::string error;
  const auto recognizer = voice::Recognizer::Open({}, &error);
  if (!recognizer) throw std::runtime_error(error);
  voice::AudioError audio_error;
  const auto audio = voice::DecodeAudio(bytes, recognizer->sample_rate(), {}, &audio_error);
  if (!audio) {
    throw std::runtime_error("--audio: " + audio_error.field + ": " + audio_error.message);
  }
  const voice::Recognition r = recognizer->Recognize(*audio, voice::CommandGrammar(words));
  nlohmann::json j = VoiceAnswerJson(r, scene);
  if (!args.Has("snapshot")) j.erase("selection");
  std::printf("%s\n", j.dump(2).c_str());
  return j["accepted"].get<bool>() ? kExitOk : kExitFailure;
}

}  // namespace tandem::app
