// Speech around the State Machine (thesis 3.3 with its Speech Recognition component): audio in, PocketSphinx
// constrained by the command language's grammar (language/grammar.h: the templates filled with the current
// dictionary, regenerated when a word is taught), the State Machine, and its reply spoken by espeak-ng. Audio that cannot be used, or that
// matches nothing in the grammar, sends the State Machine back to its initial state with a reply saying so.
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "ris/core/config.h"
#include "ris/dialogue/state_machine.h"
#include "ris/language/grammar.h"
#include "ris/speech/audio.h"
#include "ris/speech/recognizer.h"
#include "ris/speech/synthesizer.h"

namespace ris::dialogue {

/// Words a person may teach beyond those the robot knows: a grammar-constrained recognizer hears only words in
/// its grammar, so a word must be here (or known) to be taught by voice. Colours, sizes, shapes, spatial words,
/// and the Token Test's "token" and "one".
const std::vector<std::string>& default_vocabulary();

struct VoiceParams {
  speech::RecognizerParams recognizer;
  speech::Voice voice;                                   ///< The robot's.
  std::vector<std::string> vocabulary = default_vocabulary();
  int max_description_words = 4;                         ///< Words per description in the grammar [count].
  /// The spatial relations the grammar offers (their meaning is taught).
  std::vector<language::RelationWord> relations = language::default_relations();

  template <class V>
  void fields(V& v) {
    v("recognizer", recognizer)("voice", voice)("vocabulary", vocabulary)("max_description_words", max_description_words)(
        "relations", relations);
  }
  nlohmann::json to_json() const { return config::to_json(*this); }
  static VoiceParams from_json(const nlohmann::json& j, const std::string& path = "voice_session") {
    return config::from_json<VoiceParams>(j, path);
  }
};

/// One spoken exchange.
struct Exchange {
  speech::Recognition recognition;
  Turn turn;
  speech::Audio reply;  ///< turn.reply spoken.
};

class VoiceSession {
 public:
  /// `known_words` gives the robot's dictionary (e.g. the knowledge store's words); it is asked again after a
  /// turn that taught. Throws InputError when the recognizer's model cannot load.
  /// `pronunciations` gives (word, phones) pairs kept for words the recognizer's dictionary lacks (the knowledge
  /// store's, grounding::Store::pronunciations): they are used before a pronunciation derived from espeak-ng.
  using Pronunciations = std::function<std::vector<std::pair<std::string, std::string>>()>;
  VoiceSession(StateMachine& machine, std::function<std::vector<std::string>()> known_words, VoiceParams params = {},
               Pronunciations pronunciations = {});

  /// Recognizes `audio` and feeds the State Machine: the words heard, or a rejection.
  Exchange hear(const speech::Audio& audio);
  /// Recognizes `audio` by the current grammar (a word taught since joins it first), and nothing more.
  speech::Recognition recognize(const speech::Audio& audio);
  /// The reply to speak, as audio.
  speech::Audio say(const std::string& text) const;

  /// Rebuilds the grammar from the known words and the vocabulary.
  void refresh_grammar();
  /// The words of the current grammar (descriptions only, sorted).
  const std::vector<std::string>& grammar_words() const { return grammar_words_; }
  /// Words left out of the grammar because no pronunciation could be found or derived.
  const std::vector<std::string>& unpronounceable() const { return unpronounceable_; }
  std::string jsgf() const { return jsgf_; }
  /// The pronunciation the recognizer hears `word` by, or nullopt.
  std::optional<std::string> pronunciation(const std::string& word) const { return recognizer_.pronunciation(word); }

 private:
  void rebuild(std::vector<std::string> known);
  StateMachine& machine_;
  std::function<std::vector<std::string>()> known_words_;
  VoiceParams params_;
  Pronunciations pronunciations_;
  speech::Recognizer recognizer_;
  speech::Synthesizer synthesizer_;
  std::vector<std::string> known_;  // the known words the grammar was built with
  std::vector<std::string> grammar_words_, unpronounceable_;
  std::string jsgf_;
};

}  // namespace ris::dialogue
