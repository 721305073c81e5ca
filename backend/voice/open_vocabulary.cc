#include "voice/open_vocabulary.h"

namespace tandem::voice {

const std::vector<std::string>& OpenVocabulary() {
  // Function words, pronouns, everyday verbs and household nouns: what an operator says to a
  // robot when the phrase is not a command.
  static const std::vector<std::string> words = {
      "a",     "about",     "after",   "again",  "all",     "also",   "am",      "an",
      "and",   "any",       "are",     "as",     "at",      "away",   "be",      "because",
      "been",  "before",    "being",   "below",  "between", "both",   "bring",   "but",
      "by",    "call",      "came",    "can",    "chair",   "coffee", "come",    "could",
      "cup",   "day",       "did",     "do",     "does",    "done",   "door",    "down",
      "each",  "eat",       "end",     "even",   "every",   "find",   "fine",    "first",
      "for",   "from",      "get",     "give",   "go",      "going",  "good",    "got",
      "had",   "has",       "have",    "he",     "hello",   "help",   "her",     "here",
      "him",   "his",       "home",    "hot",    "how",     "hungry", "i",       "if",
      "in",    "into",      "is",      "it",     "its",     "just",   "keep",    "kitchen",
      "know",  "last",      "left",    "let",    "light",   "like",   "little",  "long",
      "look",  "made",      "make",    "man",    "many",    "may",    "maybe",   "me",
      "milk",  "more",      "morning", "most",   "move",    "much",   "music",   "must",
      "my",    "name",      "need",    "never",  "new",     "next",   "night",   "no",
      "not",   "now",       "of",      "off",    "oh",      "okay",   "old",     "on",
      "only",  "open",      "or",      "other",  "our",     "out",    "over",    "phone",
      "play",  "please",    "put",     "read",   "right",   "run",    "said",    "same",
      "say",   "see",       "she",     "should", "show",    "sit",    "sleep",   "so",
      "some",  "something", "sorry",   "stand",  "still",   "stop",   "such",    "table",
      "take",  "tea",       "tell",    "than",   "thank",   "that",   "their",   "them",
      "then",  "there",     "these",   "they",   "thing",   "think",  "thirsty", "this",
      "those", "through",   "time",    "to",     "today",   "too",    "turn",    "under",
      "up",    "us",        "use",     "very",   "walk",    "want",   "was",     "water",
      "way",   "we",        "weather", "well",   "went",    "were",   "what",    "when",
      "where", "which",     "while",   "who",    "why",     "will",   "with",    "work",
      "would", "write",     "yes",     "you",    "your",
  };
  return words;
}

}  // namespace tandem::voice
