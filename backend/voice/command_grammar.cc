#include "voice/command_grammar.h"

#include <algorithm>
#include <cctype>
#include <set>
#include <sstream>

namespace tandem::voice {
namespace {

/** Lower-cased words of letters only, without repeats, in their first order. */
std::vector<std::string> Clean(const std::vector<std::string>& words) {
  std::vector<std::string> out;
  for (std::string w : words) {
    std::transform(w.begin(), w.end(), w.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    const bool letters = !w.empty() && std::all_of(w.begin(), w.end(), [](unsigned char c) {
      return std::isalpha(c) != 0;
    });
    if (letters && std::find(out.begin(), out.end(), w) == out.end()) out.push_back(w);
  }
  return out;
}

std::string Alternatives(const std::vector<std::string>& words) {
  std::string out;
  for (const auto& w : words) out += (out.empty() ? "" : " | ") + w;
  return out;
}

std::vector<std::string> Kinds(const CommandVocabulary& v) {
  std::vector<std::string> kinds = Clean(v.kinds);
  if (std::find(kinds.begin(), kinds.end(), "object") == kinds.end()) kinds.push_back("object");
  return kinds;
}

std::vector<std::string> Split(const std::string& phrase) {
  std::istringstream in(phrase);
  std::vector<std::string> words;
  for (std::string w; in >> w;) {
    std::transform(w.begin(), w.end(), w.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    words.push_back(w);
  }
  return words;
}

std::string Join(std::vector<std::string>::const_iterator begin,
                 std::vector<std::string>::const_iterator end) {
  std::string out;
  for (auto it = begin; it != end; ++it) {
    if (*it == "the") continue;
    out += (out.empty() ? "" : " ") + *it;
  }
  return out;
}

const std::vector<std::string>& StrategyWords() {
  static const std::vector<std::string> words = {"one", "two", "three"};
  return words;
}

std::vector<std::string> GrammarWords(const CommandVocabulary& vocabulary) {
  std::set<std::string> words = {"pick", "the", "behind",   "cancel",
                                 "stop", "use", "strategy", "row"};
  for (const auto& w : StrategyWords()) words.insert(w);
  for (const auto& list : {Clean(vocabulary.rows), Clean(vocabulary.colors), Kinds(vocabulary)}) {
    words.insert(list.begin(), list.end());
  }
  return {words.begin(), words.end()};
}

std::string CommandJsgf(const CommandVocabulary& vocabulary) {
  const std::vector<std::string> rows = Clean(vocabulary.rows);
  const std::vector<std::string> colors = Clean(vocabulary.colors);
  std::ostringstream g;
  g << "#JSGF V1.0;\n"
    << "grammar tandem;\n"
    << "public <command> = <pick> | <object> | <cancel> | <strategy>;\n"
    << "<pick> = pick [the] <object> [behind [the] <object>];\n"
    << "<cancel> = cancel | stop;\n"
    << "<strategy> = [use] strategy (" << Alternatives(StrategyWords()) << ");\n";
  std::string described;
  if (!rows.empty()) described += "[<row> [row]] ";
  if (!colors.empty()) described += "[<color>] ";
  described += "<kind>";
  g << "<object> = [the] (" << described << (rows.empty() ? "" : " | <row> row") << ");\n";
  if (!rows.empty()) g << "<row> = " << Alternatives(rows) << ";\n";
  if (!colors.empty()) g << "<color> = " << Alternatives(colors) << ";\n";
  g << "<kind> = " << Alternatives(Kinds(vocabulary)) << ";\n";
  return g.str();
}

}  // namespace

Grammar CommandGrammar(const CommandVocabulary& vocabulary) {
  return {CommandJsgf(vocabulary), GrammarWords(vocabulary)};
}

const char* CommandKindName(VoiceCommand::Kind kind) {
  switch (kind) {
    case VoiceCommand::Kind::kSelect:
      return "select";
    case VoiceCommand::Kind::kPick:
      return "pick";
    case VoiceCommand::Kind::kCancel:
      return "cancel";
    case VoiceCommand::Kind::kStrategy:
      return "strategy";
  }
  return "select";
}

std::optional<VoiceCommand> ParseVoiceCommand(const std::string& phrase, std::string* error) {
  const std::vector<std::string> w = Split(phrase);
  const auto fail = [&](const std::string& why) {
    if (error) *error = why;
    return std::nullopt;
  };
  if (w.empty()) return fail("nothing was said");
  VoiceCommand c;
  if (w.size() == 1 && (w[0] == "cancel" || w[0] == "stop")) {
    c.kind = VoiceCommand::Kind::kCancel;
    return c;
  }
  const auto strategy = std::find(w.begin(), w.end(), "strategy");
  if (strategy != w.end()) {
    const auto& words = StrategyWords();
    const auto n = strategy + 1 == w.end() ? words.end()
                                           : std::find(words.begin(), words.end(), *(strategy + 1));
    if (n == words.end() || strategy + 2 != w.end()) {
      return fail("say \"strategy one\", \"strategy two\" or \"strategy three\"");
    }
    c.kind = VoiceCommand::Kind::kStrategy;
    c.strategy = static_cast<int>(n - words.begin()) + 1;
    return c;
  }
  auto begin = w.begin();
  if (*begin == "pick") {
    c.kind = VoiceCommand::Kind::kPick;
    ++begin;
  }
  const auto behind = std::find(begin, w.end(), "behind");
  c.target = Join(begin, behind);
  if (behind != w.end()) {
    if (c.kind != VoiceCommand::Kind::kPick) return fail("\"behind\" only follows \"pick ...\"");
    c.behind = Join(behind + 1, w.end());
    if (c.behind.empty()) return fail("name the object after \"behind\"");
  }
  if (c.target.empty()) return fail("name an object: \"back row red bottle\"");
  return c;
}

}  // namespace tandem::voice
