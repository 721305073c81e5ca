#pragma once
/**
 * @file The open vocabulary that a phrase of the command grammar must beat: about two hundred
 * common English words. Speech outside the grammar is explained about as well or better by a
 * loop over these (less the grammar's own words) as by any path through the grammar; a phrase
 * of the grammar is explained best by the grammar. (The en-us LM's most frequent 200-1000
 * words in their place refused no more phrases.)
 */

#include <string>
#include <vector>

namespace tandem::voice {

/** The words, lower case, each in pocketsphinx's en-us dictionary (tests/voice checks). */
const std::vector<std::string>& OpenVocabulary();

}  // namespace tandem::voice
