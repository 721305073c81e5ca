#pragma once
/**
 * @file The operator's spoken commands (paper 002, section 5.2: select a row, then an object in
 * it; pick; cancel; a strategy): the JSGF grammar the recognizer decodes against, generated
 * from the words the current scene offers, and the parse of a recognised phrase back into a
 * command. Plain strings: what a row, color or kind means is the caller's (task::ObjectQuery).
 *
 *   pick [the] <object> [behind [the] <object>]          pick the back row red bottle
 *   <object>                                             back row red bottle | front row
 *   cancel | stop
 *   [use] strategy (one | two | three)
 *   <object> = [the] ([<row> [row]] [<color>] <kind> | <row> row)
 */

#include <optional>
#include <string>
#include <vector>

namespace tandem::voice {

/** The words of the scene the operator can name. Empty lists leave their slot out. */
struct CommandVocabulary {
  std::vector<std::string> rows;    ///< "front", "back"
  std::vector<std::string> colors;  ///< perception::ColorNames of the objects in view
  std::vector<std::string> kinds;   ///< "box", "bottle"; "object" is always there
};

/** A grammar for the recognizer. */
struct Grammar {
  std::string jsgf;                ///< JSGF text, public rule <command>
  std::vector<std::string> words;  ///< every word it can say, sorted
};

/**
 * The grammar of the phrases above over `vocabulary`. Words are lower-cased; a word with
 * anything but letters is dropped (the dictionary would not know it).
 */
Grammar CommandGrammar(const CommandVocabulary& vocabulary);

/** A recognised phrase as a command. */
struct VoiceCommand {
  enum class Kind { kSelect, kPick, kCancel, kStrategy };
  Kind kind = Kind::kSelect;
  /** kSelect / kPick: the object's words ("back row red bottle", "front row"). */
  std::string target;
  /** kPick: the front object the target stands behind ("front row green box"), may be empty. */
  std::string behind;
  /** kStrategy: 1, 2 or 3. */
  int strategy = 0;
};

/** "select", "pick", "cancel", "strategy". */
const char* CommandKindName(VoiceCommand::Kind kind);

/**
 * Parses a phrase of the grammar (the recognizer's hypothesis). nullopt and *error naming the
 * word for anything the grammar cannot say.
 */
std::optional<VoiceCommand> ParseVoiceCommand(const std::string& phrase, std::string* error);

}  // namespace tandem::voice
