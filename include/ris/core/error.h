// Error types shared by every ris component.
//
// ris distinguishes four kinds of failure (see the README, "Conventions"):
//  - a broken invariant is a bug and is checked with assert();
//  - bad user input (an unknown word, a NaN feature, a corrupt file) throws InputError or one of its kinds,
//    whose message names the bad value and what was expected;
//  - what the machine lacks (EGL, espeak-ng, a display, a sound card, a model file, a program module) throws
//    EnvironmentError: the input was fine, the machine cannot do it;
//  - an expected outcome (no object in a frame, a low-confidence prediction, a touch that met nothing) is a
//    returned status.
// The ris program maps them to exit codes: 1 InputError, 2 usage, 3 StoreError, 4 internal error (a bug),
// 5 EnvironmentError.
#pragma once

#include <stdexcept>
#include <string>

namespace ris {

/// Bad input from a user or a caller: the message names the offending value and what was expected.
class InputError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
  ~InputError() override;
};

/// A query word that is not in the dictionary. `word()` is the unknown word; the message suggests the
/// nearest known words.
class UnknownWordError : public InputError {
 public:
  UnknownWordError(std::string word, const std::string& message)
      : InputError(message), word_(std::move(word)) {}
  ~UnknownWordError() override;
  const std::string& word() const { return word_; }

 private:
  std::string word_;
};

/// A persistent store that cannot be opened, read or written (corrupt file, foreign file, I/O failure).
class StoreError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
  ~StoreError() override;
};

/// Something the machine lacks or refuses: no EGL display, no espeak-ng, no window system, no sound card, a
/// missing acoustic model, a program module that cannot be loaded. The message names what is missing and,
/// where it can, how to get it.
class EnvironmentError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
  ~EnvironmentError() override;
};

/// The ris program's exit codes.
enum ExitCode : int {
  kExitOk = 0,
  kExitInput = 1,        ///< InputError: the message names the bad value.
  kExitUsage = 2,        ///< The command line itself: an unknown option, a missing argument.
  kExitStore = 3,        ///< StoreError.
  kExitInternal = 4,     ///< Any other exception: a bug in ris; please report it with the message.
  kExitEnvironment = 5,  ///< EnvironmentError.
};

}  // namespace ris
