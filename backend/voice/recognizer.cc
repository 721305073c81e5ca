#include "voice/recognizer.h"

#include <pocketsphinx.h>
#include <sphinxbase/cmn.h>
#include <sphinxbase/feat.h>
#include <sphinxbase/genrand.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <mutex>
#include <stdexcept>

#include "voice/open_vocabulary.h"

namespace tandem::voice {
namespace {

constexpr int kSampleRate = 16000;
constexpr int kFrameSamples = 160;  // 10 ms frames
constexpr const char* kCommandSearch = "command";
constexpr const char* kOpenSearch = "open";

bool IsFiller(const char* word) { return word[0] == '<' || word[0] == '[' || word[0] == '('; }

/** One decode's path: its score, its words and the frames they cover. */
struct Path {
  std::string hypothesis;
  int32 score = 0;
  std::vector<RecognisedWord> words;
  std::vector<char> covered;  ///< per frame: a word (not silence or filler) explains it
};

}  // namespace

struct Recognizer::Impl {
  RecognizerParams params;
  cmd_ln_t* config = nullptr;
  ps_decoder_t* ps = nullptr;
  std::vector<mfcc_t> initial_mean;
  std::string grammar;  ///< the JSGF text of kCommandSearch (the open loop's words with it)
  mutable std::mutex mutex;

  ~Impl() {
    if (ps != nullptr) ps_free(ps);
    if (config != nullptr) cmd_ln_free_r(config);
  }

  /** Decodes the whole of `audio` with `search`; frames counted from the utterance's start. */
  Path Decode(const Audio& audio, const char* search, bool keep_path) {
    ps_set_search(ps, search);
    ps_start_utt(ps);
    ps_process_raw(ps, audio.samples.data(), audio.samples.size(), FALSE, FALSE);
    ps_end_utt(ps);
    Path p;
    int32 score = 0;
    const char* hyp = ps_get_hyp(ps, &score);
    p.hypothesis = hyp != nullptr ? hyp : "";
    p.score = score;
    if (!keep_path) return p;
    const size_t frames = audio.samples.size() / kFrameSamples;
    p.covered.assign(frames, 0);
    int first = -1;
    for (ps_seg_t* s = ps_seg_iter(ps); s != nullptr; s = ps_seg_next(s)) {
      int sf = 0, ef = 0;
      ps_seg_frames(s, &sf, &ef);
      if (first < 0 && sf >= 0) first = sf;  // frame numbers run on across utterances
      const char* word = ps_seg_word(s);
      if (IsFiller(word) || sf < 0) continue;
      std::string w = word;
      if (const auto paren = w.find('('); paren != std::string::npos) w.resize(paren);
      p.words.push_back({w, (sf - first) / 100.0, (ef - first + 1) / 100.0});
      for (int f = sf - first; f <= ef - first; ++f) {
        if (f >= 0 && static_cast<size_t>(f) < frames) p.covered[static_cast<size_t>(f)] = 1;
      }
    }
    return p;
  }

  /** Compiles the command grammar and the open loop of the open vocabulary's other words. */
  void SetGrammar(const Grammar& g) {
    grammar.clear();
    if (ps_set_jsgf_string(ps, kCommandSearch, g.jsgf.c_str()) < 0) {
      throw std::invalid_argument("grammar: the JSGF text does not compile");
    }
    // The garbage model: the open vocabulary without the grammar's own words (with them, a
    // short command such as "front row" scored as well through the loop).
    std::vector<std::string> words = OpenVocabulary();
    std::erase_if(words, [&](const std::string& w) {
      return std::find(g.words.begin(), g.words.end(), w) != g.words.end();
    });
    std::string loop = "#JSGF V1.0;\ngrammar open;\npublic <open> = <word>+;\n<word> = ";
    for (size_t i = 0; i < words.size(); ++i) loop += (i > 0 ? " | " : "") + words[i];
    loop += ";\n";
    if (ps_set_jsgf_string(ps, kOpenSearch, loop.c_str()) < 0) {
      throw std::invalid_argument("grammar: a word is not in the dictionary");
    }
    grammar = g.jsgf;
  }

  /** The loud frames' fraction that `path` leaves to silence or fillers. */
  double Unexplained(const Audio& audio, const Path& path) const {
    const size_t frames = path.covered.size();
    std::vector<double> rms(frames, 0.0);
    double peak = 0;
    for (size_t f = 0; f < frames; ++f) {
      double sum = 0;
      for (size_t k = 0; k < kFrameSamples; ++k) {
        const double v = audio.samples[f * kFrameSamples + k];
        sum += v * v;
      }
      rms[f] = std::sqrt(sum / kFrameSamples);
      peak = std::max(peak, rms[f]);
    }
    int loud = 0, unexplained = 0;
    for (size_t f = 0; f < frames; ++f) {
      if (rms[f] < params.loud_fraction_of_peak * peak || peak <= 0) continue;
      ++loud;
      if (path.covered[f] == 0) ++unexplained;
    }
    return loud > 0 ? static_cast<double>(unexplained) / loud : 1.0;
  }
};

void RecognizerParams::Validate() const {
  const auto require = [](bool ok, const char* field, const char* what) {
    if (!ok) throw std::invalid_argument(std::string(field) + ": " + what);
  };
  require(!model_dir.empty(), "model_dir", "must name the model folder");
  require(std::isfinite(max_open_gap_per_frame) && std::abs(max_open_gap_per_frame) <= 1000,
          "max_open_gap_per_frame", "must be finite, within +-1000");
  require(max_unexplained_fraction >= 0 && max_unexplained_fraction <= 1,
          "max_unexplained_fraction", "must be in [0, 1]");
  require(loud_fraction_of_peak > 0 && loud_fraction_of_peak < 1, "loud_fraction_of_peak",
          "must be in (0, 1)");
}

Recognizer::Recognizer(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
Recognizer::~Recognizer() = default;

std::unique_ptr<Recognizer> Recognizer::Open(const RecognizerParams& params, std::string* error) {
  params.Validate();
  auto impl = std::make_unique<Impl>();
  impl->params = params;
  const std::string hmm = params.model_dir + "/en-us";
  const std::string dict = params.model_dir + "/cmudict-en-us.dict";
  const std::string seed = std::to_string(params.dither_seed);
  impl->config =
      cmd_ln_init(nullptr, ps_args(), TRUE, "-hmm", hmm.c_str(), "-dict", dict.c_str(), "-logfn",
                  "/dev/null", "-dither", "yes", "-seed", seed.c_str(), nullptr);
  if (impl->config != nullptr) impl->ps = ps_init(impl->config);
  if (impl->ps == nullptr) {
    if (error != nullptr)
      *error = "cannot load the speech model from " + params.model_dir +
               " (is pocketsphinx-en-us installed?)";
    return nullptr;
  }
  const cmn_t* cmn = ps_get_feat(impl->ps)->cmn_struct;
  impl->initial_mean.assign(cmn->cmn_mean, cmn->cmn_mean + cmn->veclen);
  return std::unique_ptr<Recognizer>(new Recognizer(std::move(impl)));
}

int Recognizer::sample_rate() const { return kSampleRate; }

std::vector<std::string> Recognizer::UnknownWords(const std::vector<std::string>& words) const {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  std::vector<std::string> unknown;
  for (const auto& w : words) {
    char* phones = ps_lookup_word(impl_->ps, w.c_str());
    if (phones == nullptr) unknown.push_back(w);
    ckd_free(phones);
  }
  return unknown;
}

Recognition Recognizer::Recognize(const Audio& audio, const Grammar& grammar) {
  if (audio.sample_rate != kSampleRate) {
    throw std::invalid_argument("audio: the recognizer takes 16000 Hz, not " +
                                std::to_string(audio.sample_rate));
  }
  const auto start = std::chrono::steady_clock::now();
  std::lock_guard<std::mutex> lock(impl_->mutex);
  if (grammar.jsgf != impl_->grammar) impl_->SetGrammar(grammar);
  // Every phrase from the same start: the model's cepstral mean, the dither's seed.
  genrand_seed(static_cast<unsigned long>(impl_->params.dither_seed));
  cmn_live_set(ps_get_feat(impl_->ps)->cmn_struct, impl_->initial_mean.data());
  impl_->Decode(audio, kOpenSearch, false);  // sets the live cepstral mean on this audio
  const Path command = impl_->Decode(audio, kCommandSearch, true);
  const Path open = impl_->Decode(audio, kOpenSearch, false);

  Recognition r;
  r.phrase = command.hypothesis;
  r.words = command.words;
  r.audio_s = audio.seconds();
  const auto frames = static_cast<double>(std::max<size_t>(1, command.covered.size()));
  r.open_gap_per_frame = command.hypothesis.empty() ? 0.0 : (open.score - command.score) / frames;
  r.unexplained_fraction = impl_->Unexplained(audio, command);
  const RecognizerParams& p = impl_->params;
  if (r.phrase.empty()) {
    r.reason = "no phrase of the grammar fits what was said";
  } else if (r.unexplained_fraction > p.max_unexplained_fraction) {
    r.reason = "most of what was said is not in the grammar (heard \"" + r.phrase + "\" in " +
               std::to_string(static_cast<int>(std::lround(100 * (1 - r.unexplained_fraction)))) +
               " % of the speech)";
  } else if (r.open_gap_per_frame > p.max_open_gap_per_frame) {
    r.reason = "what was said sounds more like other words than like \"" + r.phrase + "\"";
  } else {
    r.accepted = true;
  }
  r.decode_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  return r;
}

}  // namespace tandem::voice
