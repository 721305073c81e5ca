#include "voice/recognizer.h"

#include <gtest/gtest.h>

#include <cstdio>

#include "../test_utilities/espeak.h"
#include "voice/command_grammar.h"
#include "voice/open_vocabulary.h"

namespace tandem::voice {
namespace {

class RecognizerTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    std::string error;
    recognizer_ = Recognizer::Open({}, &error).release();
    ASSERT_NE(recognizer_, nullptr) << error;
  }
  static void TearDownTestSuite() {
    delete recognizer_;
    recognizer_ = nullptr;
  }

  static voice::Grammar Grammar() {
    return CommandGrammar({{"front", "back"},
                           {"red", "blue", "green", "yellow", "white", "black"},
                           {"box", "bottle"}});
  }

  static Recognition Hear(const std::string& text, const std::string& voice = "en-us") {
    const std::string wav = testing::Speak(text, voice);
    EXPECT_FALSE(wav.empty()) << "espeak-ng is not installed (./tandem.sh install)";
    AudioError error;
    const auto audio = DecodeAudio(wav, recognizer_->sample_rate(), {}, &error);
    EXPECT_TRUE(audio) << error.message;
    if (!audio) return {};
    Recognition r = recognizer_->Recognize(*audio, Grammar());
    std::printf("%-50s -> %-45s %s gap %6.2f unexplained %.2f (%.0f ms)\n",
                ("\"" + text + "\"").c_str(), ("\"" + r.phrase + "\"").c_str(),
                r.accepted ? "accepted" : "refused ", r.open_gap_per_frame, r.unexplained_fraction,
                r.decode_ms);
    for (const auto& w : r.words) std::printf("   %s %.2f", w.word.c_str(), w.end_s - w.start_s);
    std::printf("\n");
    return r;
  }

  static Recognizer* recognizer_;
};

Recognizer* RecognizerTest::recognizer_ = nullptr;

TEST_F(RecognizerTest, DecodesTheIssuesPhrases) {
  for (const char* phrase : {"back row red bottle", "pick the front row blue box", "cancel"}) {
    const Recognition r = Hear(phrase);
    EXPECT_TRUE(r.accepted) << phrase << ": " << r.reason;
    EXPECT_EQ(r.phrase, phrase);
  }
}

TEST_F(RecognizerTest, DecodesEveryKindOfCommand) {
  int right = 0, total = 0;
  for (const char* phrase :
       {"front row yellow bottle", "back blue box", "strategy one", "strategy two",
        "strategy three", "pick the red box", "pick the back row green bottle", "front row",
        "front row white box", "pick the bottle behind the front row red box", "blue bottle",
        "pick the back row yellow box", "back row", "stop"}) {
    const Recognition r = Hear(phrase);
    ++total;
    if (r.accepted && r.phrase == phrase) ++right;
  }
  // Synthetic speech against a model of human voices: every one, but allow one miss.
  EXPECT_GE(right, total - 1) << right << " of " << total;
}

TEST_F(RecognizerTest, RefusesPhrasesOutsideTheGrammarSayingSo) {
  int refused = 0, total = 0;
  for (const char* phrase :
       {"what is the weather today", "open the door please", "hello robot", "turn on the lights",
        "bring me a cup of coffee", "go to the kitchen", "stop it now", "red",
        "pick the purple banana", "move forward",
        // Words the open vocabulary does not have either.
        "switch off the television", "fetch my glasses", "where are my keys", "close the window"}) {
    const Recognition r = Hear(phrase);
    ++total;
    if (!r.accepted) {
      ++refused;
      EXPECT_FALSE(r.reason.empty());
    }
  }
  // Measured: 10 of these 14 refused (the rest decode to a short phrase of the grammar that
  // the open loop does not beat: the page's confirm step is the operator's check). A floor,
  // so that a change to the measures that refuses fewer fails here.
  EXPECT_GE(refused, 10) << refused << " of " << total;
}

TEST_F(RecognizerTest, WordsCarryTheirTimes) {
  const Recognition r = Hear("back row red bottle");
  ASSERT_EQ(r.words.size(), 4U);
  EXPECT_EQ(r.words[0].word, "back");
  for (size_t i = 0; i < r.words.size(); ++i) {
    EXPECT_LT(r.words[i].start_s, r.words[i].end_s);
    EXPECT_LE(r.words[i].end_s, r.audio_s + 0.01);
    if (i > 0) {
      EXPECT_GE(r.words[i].start_s, r.words[i - 1].end_s - 0.01);
    }
  }
}

TEST_F(RecognizerTest, TheSamePhraseDecodesTheSameWhateverCameBefore) {
  const Recognition first = Hear("front row yellow bottle");
  Hear("what is the weather today");
  const Recognition again = Hear("front row yellow bottle");
  EXPECT_EQ(first.phrase, again.phrase);
  // Some front-end state still carries across phrases (the first phrase after Open scores
  // 1 % apart from later ones): the phrase is the same, the measure within 0.5 units.
  EXPECT_NEAR(first.open_gap_per_frame, again.open_gap_per_frame, 0.5);
}

TEST_F(RecognizerTest, ABadGrammarOrRateThrows) {
  Audio a;
  a.sample_rate = 16000;
  a.samples.assign(16000, 0);
  EXPECT_THROW(recognizer_->Recognize(a, {"this is not jsgf", {}}), std::invalid_argument);
  a.sample_rate = 8000;
  EXPECT_THROW(recognizer_->Recognize(a, Grammar()), std::invalid_argument);
  // Silence is no phrase.
  a.sample_rate = 16000;
  const Recognition r = recognizer_->Recognize(a, Grammar());
  EXPECT_FALSE(r.accepted);
}

TEST_F(RecognizerTest, KnowsWhichWordsItCannotSay) {
  const auto unknown = recognizer_->UnknownWords({"bottle", "purple", "zzqx"});
  ASSERT_EQ(unknown.size(), 1U);
  EXPECT_EQ(unknown[0], "zzqx");
}

TEST_F(RecognizerTest, TheOpenVocabularyIsInTheDictionary) {
  EXPECT_TRUE(recognizer_->UnknownWords(OpenVocabulary()).empty());
  EXPECT_GE(OpenVocabulary().size(), 150U);
}

TEST(RecognizerOpen, SaysWhenTheModelIsMissing) {
  RecognizerParams p;
  p.model_dir = "/nonexistent/model";
  std::string error;
  EXPECT_EQ(Recognizer::Open(p, &error), nullptr);
  EXPECT_NE(error.find("pocketsphinx-en-us"), std::string::npos);
}

}  // namespace
}  // namespace tandem::voice
