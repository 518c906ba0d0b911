#pragma once
/// @file
/// Text normalisation and tokenisation for questions: UTF-8 validation, Unicode NFC, case
/// folding, accent-insensitive matching keys, word and punctuation tokens (ICU underneath).

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace qaview::language {

/// A question after normalisation.
struct NormalizedText {
  std::string text;          ///< NFC, case-folded (Unicode full folding), UTF-8; controls replaced by spaces
  std::size_t replaced = 0;  ///< invalid UTF-8 sequences replaced by U+FFFD
  std::size_t controls = 0;  ///< control characters replaced by a space
};

/// Normalises raw bytes: invalid UTF-8 sequences become U+FFFD (counted), control characters
/// (Cc, except none are kept) become spaces, the rest is put in Unicode NFC and case-folded.
/// Never throws for any input.
NormalizedText normalize_text(std::string_view utf8) noexcept;

/// Accent-insensitive matching key of already normalised text: NFD with the non-spacing marks
/// (Mn) removed, typographic apostrophes and dashes mapped to ASCII. "José" → "jose".
std::string matching_key(std::string_view normalized_utf8);

/// Kind of a token.
enum class TokenKind {
  Word,         ///< letters, digits, inner apostrophes / hyphens / periods ("o'neil", "e-mail", "101b")
  Punctuation,  ///< . , ; : ! ? and quotes
  Symbol        ///< anything else (emoji, U+FFFD, maths signs): kept but ignored by the grammar
};

/// One token of a question.
struct Token {
  std::string text;  ///< normalised (NFC, case-folded) surface form
  std::string key;   ///< matching key (see matching_key)
  TokenKind kind = TokenKind::Word;
  std::string tag;  ///< part-of-speech tag (Penn Treebank names), filled by the parser
};

/// Splits normalised text into tokens. A possessive or contracted "'s" / "s'" becomes its own
/// token "'s" (Penn POS). Never throws except std::bad_alloc.
std::vector<Token> tokenize(std::string_view normalized_utf8);

}  // namespace qaview::language
