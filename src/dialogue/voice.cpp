#include "ris/dialogue/voice.h"

#include <algorithm>
#include <fmt/format.h>
#include <set>
#include <sstream>

#include "ris/core/error.h"
#include "ris/language/grammar.h"
#include "ris/speech/grammar.h"
#include "ris/speech/pronunciation.h"

namespace ris::dialogue {

const std::vector<std::string>& default_vocabulary() {
  static const std::vector<std::string> v = {
      "red",    "green",  "blue",   "yellow", "white",  "black",    "orange", "purple", "pink",  "brown", "grey",
      "small",  "large",  "big",    "little", "circle", "square",   "ball",   "box",    "cup",   "token", "one",
      "top",    "middle", "bottom", "left",   "right",  "front",    "back",   "my",     "your"};
  return v;
}

VoiceSession::VoiceSession(StateMachine& machine, std::function<std::vector<std::string>()> known_words, VoiceParams params,
                           Pronunciations pronunciations)
    : machine_(machine), known_words_(std::move(known_words)), params_(std::move(params)),
      pronunciations_(std::move(pronunciations)), recognizer_(params_.recognizer) {
  params_.voice.validate();
  refresh_grammar();
}

void VoiceSession::refresh_grammar() { rebuild(known_words_ ? known_words_() : std::vector<std::string>{}); }

void VoiceSession::rebuild(std::vector<std::string> known) {
  known_ = std::move(known);
  std::set<std::string> words(params_.vocabulary.begin(), params_.vocabulary.end());
  words.insert(known_.begin(), known_.end());
  auto pronounceable = [&](const std::string& w) {
    if (!speech::speakable(w)) return false;
    if (recognizer_.has_word(w)) return true;
    const auto phones = speech::Recognizer::pronounce(w);
    if (!phones) return false;
    recognizer_.add_word(w, *phones);
    return true;
  };
  grammar_words_.clear();
  unpronounceable_.clear();
  // Kept pronunciations first, for the words the dictionary lacks; one the model cannot take is left out.
  if (pronunciations_) {
    std::vector<std::pair<std::string, std::string>> kept;
    for (auto& [w, phones] : pronunciations_()) {
      if (!speech::speakable(w) || recognizer_.has_word(w)) continue;
      std::istringstream in(phones);
      bool model = true;
      for (std::string p; model && in >> p;) model = speech::model_phone(p);
      if (model) kept.emplace_back(std::move(w), std::move(phones));
    }
    if (!kept.empty()) recognizer_.add_words(kept);  // the decoder rebuilt once
  }
  language::Lexicon lexicon;
  lexicon.relations = params_.relations;
  lexicon.max_description_words = params_.max_description_words;
  for (const auto& w : words) {
    if (language::reserved_word(w, params_.relations)) continue;
    // Only words that can be spoken: the grammar's letters, with a pronunciation.
    if (!pronounceable(w)) {
      unpronounceable_.push_back(w);
      continue;
    }
    grammar_words_.push_back(w);
    // A plural only where the dictionary has it ("squares", not "larges"): fewer words to confuse.
    if (!recognizer_.has_word(language::plural_of(w))) lexicon.without_plural.push_back(w);
  }
  lexicon.words = grammar_words_;
  const language::Grammar grammar(lexicon);
  std::vector<std::string> all;
  for (const auto& w : grammar.vocabulary()) {
    if (!pronounceable(w)) throw EnvironmentError(fmt::format("speech: no pronunciation for the template word '{}'", w));
    all.push_back(w);
  }
  jsgf_ = grammar.jsgf();
  recognizer_.set_grammar(jsgf_, all);
}

speech::Recognition VoiceSession::recognize(const speech::Audio& audio) {
  // A word taught since the last utterance (by voice, by text, by another program) joins the grammar first.
  if (known_words_)
    if (auto now = known_words_(); now != known_) rebuild(std::move(now));
  return recognizer_.recognize(audio);
}

Exchange VoiceSession::hear(const speech::Audio& audio) {
  Exchange x;
  x.recognition = recognize(audio);
  switch (x.recognition.status) {
    case speech::RecognitionStatus::recognized: x.turn = machine_.hear(x.recognition.text); break;
    case speech::RecognitionStatus::rejected_audio: x.turn = machine_.rejected(x.recognition.message); break;
    case speech::RecognitionStatus::no_match:
    case speech::RecognitionStatus::out_of_grammar: x.turn = machine_.rejected("I heard no command I know"); break;
  }
  x.reply = say(x.turn.reply);
  return x;
}

speech::Audio VoiceSession::say(const std::string& text) const {
  if (text.empty()) return {};
  return synthesizer_.speak(text, params_.voice);
}

}  // namespace ris::dialogue
