// Error types shared by every ris component.
//
// ris distinguishes three kinds of failure (see the README, "Conventions"):
//  - a broken invariant is a bug and is checked with assert();
//  - bad user input (an unknown word, a NaN feature, a corrupt file) throws one of the exceptions below,
//    whose message names the bad value and what was expected;
//  - an expected outcome (no object in a frame, a low-confidence prediction) is a returned status.
#pragma once

#include <stdexcept>
#include <string>

namespace ris {

/// Bad input from a user or a caller: the message names the offending value and what was expected.
class InputError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// A query word that is not in the dictionary. `word()` is the unknown word; the message suggests the
/// nearest known words.
class UnknownWordError : public InputError {
 public:
  UnknownWordError(std::string word, const std::string& message)
      : InputError(message), word_(std::move(word)) {}
  const std::string& word() const { return word_; }

 private:
  std::string word_;
};

/// A persistent store that cannot be opened, read or written (corrupt file, foreign file, I/O failure).
class StoreError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace ris
