#pragma once
/**
 * @file Speech recognition of one push-to-talk phrase against a JSGF grammar with CMU
 * pocketsphinx (Debian's 5prealpha and its en-us continuous model), and the refusal of a
 * phrase the grammar cannot say.
 *
 * A grammar decoder always answers with some path through its grammar, so every phrase is
 * also judged against what else the audio could be (a garbage model):
 *  - the open loop (a garbage model): the same audio decoded by any sequence of the open
 *    vocabulary's common English words other than the grammar's own (open_vocabulary.h). A
 *    phrase of the grammar scores better through the grammar; speech outside it scores
 *    better, or nearly as well, through the loop. The gap is compared per 10 ms frame;
 *  - unexplained speech: the grammar path's silences and fillers must lie where the audio is
 *    quiet; speech the decoder could only call silence was not in the grammar.
 * Each utterance is decoded after a first pass over the same audio that sets the live
 * cepstral mean (the model's initial mean is far from a browser microphone's or a
 * synthesiser's, and the first words were lost), with dither against digital silence; the
 * mean and the dither's seed are reset before every phrase, so a phrase decodes the same
 * whatever came before. (Pocketsphinx's all-phone search, the other classic competitor,
 * hangs on this model's phone LM in Debian's 5prealpha.)
 */

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "voice/audio.h"
#include "voice/command_grammar.h"

namespace tandem::voice {

/** Where the model is and when a phrase is refused. */
struct RecognizerParams {
  /** The model folder: `<dir>/en-us` (acoustic model) and `<dir>/cmudict-en-us.dict`. */
  std::string model_dir = TANDEM_POCKETSPHINX_MODELDIR "/en-us";
  /**
   * Refused when the open loop's path score comes within this of the grammar's per 10 ms
   * frame, or beats it (pocketsphinx's scaled log units). Measured on espeak-ng phrases
   * (tests/voice prints them): in the grammar -28..-4.0; outside -19..+1, 5 of 14 above -3.
   */
  double max_open_gap_per_frame = -3.0;
  /**
   * Refused when more than this fraction of the loud frames lie in the grammar path's
   * silences. In the grammar 0-0.06; outside 0-1, 7 of 14 above 0.5.
   */
  double max_unexplained_fraction = 0.5;
  /** A frame is loud when its RMS is at least this fraction of the phrase's loudest. */
  double loud_fraction_of_peak = 0.1;
  /** Random seed of the dither (decoding is deterministic for one seed). */
  int dither_seed = 1;
  /** Throws std::invalid_argument naming the field out of range. */
  void Validate() const;
};

/** One recognised word with its time in the audio, s. */
struct RecognisedWord {
  std::string word;
  double start_s = 0, end_s = 0;
};

/** What Recognize heard. */
struct Recognition {
  /** The grammar's best phrase ("" when no path through the grammar reached its end). */
  std::string phrase;
  std::vector<RecognisedWord> words;
  /** The phrase is the operator's (false: refused, `reason` says why). */
  bool accepted = false;
  std::string reason;
  /** The two measures above, for the record and the page. */
  double open_gap_per_frame = 0;
  double unexplained_fraction = 0;
  double audio_s = 0, decode_ms = 0;
};

/** A pocketsphinx decoder; one phrase at a time (calls are serialised). */
class Recognizer {
 public:
  /** nullptr and *error when the model cannot be loaded (pocketsphinx-en-us not installed). */
  static std::unique_ptr<Recognizer> Open(const RecognizerParams& params, std::string* error);
  ~Recognizer();
  Recognizer(const Recognizer&) = delete;
  Recognizer& operator=(const Recognizer&) = delete;

  /** The model's sample rate (16 kHz): DecodeAudio's `rate`. */
  int sample_rate() const;

  /** The grammar's words the dictionary does not know (they cannot be recognised). */
  std::vector<std::string> UnknownWords(const std::vector<std::string>& words) const;

  /**
   * Decodes `audio` (at sample_rate()) against `grammar` (compiled once and kept while the
   * same grammar comes again). Throws std::invalid_argument when the grammar does not compile
   * or the audio's rate is wrong.
   */
  Recognition Recognize(const Audio& audio, const Grammar& grammar);

 private:
  struct Impl;
  explicit Recognizer(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace tandem::voice
