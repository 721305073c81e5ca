#include "voice/command_grammar.h"

#include <gtest/gtest.h>

namespace tandem::voice {
namespace {

CommandVocabulary Doro() {
  return {{"front", "back"}, {"red", "blue", "Green", "x-1"}, {"box", "bottle"}};
}

TEST(CommandGrammar, ListsTheScenesWordsOnly) {
  const std::string g = CommandGrammar(Doro()).jsgf;
  EXPECT_NE(g.find("#JSGF V1.0;"), std::string::npos);
  EXPECT_NE(g.find("public <command>"), std::string::npos);
  EXPECT_NE(g.find("<color> = red | blue | green;"), std::string::npos) << g;
  EXPECT_NE(g.find("<row> = front | back;"), std::string::npos) << g;
  EXPECT_NE(g.find("<kind> = box | bottle | object;"), std::string::npos) << g;
  EXPECT_EQ(g.find("yellow"), std::string::npos);
  EXPECT_EQ(g.find("x-1"), std::string::npos);  // not a word the dictionary could know
}

TEST(CommandGrammar, LeavesOutEmptySlots) {
  const std::string g = CommandGrammar({{}, {}, {}}).jsgf;
  EXPECT_EQ(g.find("<color>"), std::string::npos) << g;
  EXPECT_EQ(g.find("<row>"), std::string::npos) << g;
  EXPECT_NE(g.find("<kind> = object;"), std::string::npos) << g;
}

TEST(CommandGrammar, WordsAreEverythingItCanSay) {
  const auto words = CommandGrammar(Doro()).words;
  for (const char* w : {"pick", "behind", "cancel", "strategy", "three", "front", "green", "bottle",
                        "object", "row", "the"}) {
    EXPECT_NE(std::find(words.begin(), words.end(), w), words.end()) << w;
  }
  EXPECT_EQ(std::find(words.begin(), words.end(), "Green"), words.end());
}

TEST(ParseVoiceCommand, SelectsPicksCancelsAndSetsStrategies) {
  std::string error;
  auto c = ParseVoiceCommand("back row red bottle", &error);
  ASSERT_TRUE(c) << error;
  EXPECT_EQ(c->kind, VoiceCommand::Kind::kSelect);
  EXPECT_EQ(c->target, "back row red bottle");

  c = ParseVoiceCommand("pick the front row blue box", &error);
  ASSERT_TRUE(c) << error;
  EXPECT_EQ(c->kind, VoiceCommand::Kind::kPick);
  EXPECT_EQ(c->target, "front row blue box");
  EXPECT_TRUE(c->behind.empty());

  c = ParseVoiceCommand("pick the bottle behind the front row green box", &error);
  ASSERT_TRUE(c) << error;
  EXPECT_EQ(c->target, "bottle");
  EXPECT_EQ(c->behind, "front row green box");

  c = ParseVoiceCommand("cancel", &error);
  ASSERT_TRUE(c);
  EXPECT_EQ(c->kind, VoiceCommand::Kind::kCancel);

  c = ParseVoiceCommand("use strategy three", &error);
  ASSERT_TRUE(c);
  EXPECT_EQ(c->kind, VoiceCommand::Kind::kStrategy);
  EXPECT_EQ(c->strategy, 3);

  c = ParseVoiceCommand("back row", &error);
  ASSERT_TRUE(c);
  EXPECT_EQ(c->target, "back row");
}

TEST(ParseVoiceCommand, RefusesWhatTheGrammarCannotSay) {
  std::string error;
  EXPECT_FALSE(ParseVoiceCommand("", &error));
  EXPECT_FALSE(ParseVoiceCommand("strategy four", &error));
  EXPECT_NE(error.find("strategy one"), std::string::npos);
  EXPECT_FALSE(ParseVoiceCommand("red box behind blue box", &error));
  EXPECT_FALSE(ParseVoiceCommand("pick the box behind", &error));
  EXPECT_FALSE(ParseVoiceCommand("pick", &error));
}

}  // namespace
}  // namespace tandem::voice
