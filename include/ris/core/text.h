// Text of commands typed or heard, and of words: UTF-8 decoded strictly, split into lower-case words, and shown
// safely in messages.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace ris {

/// The length (1 to 4) of the well-formed UTF-8 sequence at text[i], storing its code point in `code_point`;
/// 0 when the bytes there are not well-formed UTF-8 (RFC 3629: no overlong forms, no surrogates, nothing above
/// U+10FFFF, no stray continuation bytes, no truncated sequence).
std::size_t utf8_sequence(std::string_view text, std::size_t i, char32_t& code_point);
/// Whether all of `text` is well-formed UTF-8; `bad_at` gets the offset of the first byte that is not.
bool valid_utf8(std::string_view text, std::size_t* bad_at = nullptr);

/// `text` for an error message: at most `max_bytes` of it (cut at a character, then "… (N bytes)"), control
/// characters and bytes that are not UTF-8 as \xNN.
std::string printable(std::string_view text, std::size_t max_bytes = 64);

/// The words of `text`, lower-cased (ASCII letters; other letters are kept as they are): runs of letters of any
/// script, of the characters in `also`, and (with `digits`) of ASCII digits. ASCII punctuation, white space,
/// Latin-1 and general punctuation (U+00A0–U+00BF, ×, ÷, U+2000–U+206F, U+3000–U+3003) and bytes that are not
/// UTF-8 separate words.
std::vector<std::string> lowercase_words(const std::string& text, std::string_view also = "'", bool digits = false);

/// A non-negative decimal integer of at most 18 digits (a seed, a count), or nullopt for anything else: empty
/// text, a sign, other characters.
std::optional<std::uint64_t> whole_number(std::string_view text);

/// `words` joined by single spaces ("red large circle").
std::string join_words(const std::vector<std::string>& words);

}  // namespace ris
