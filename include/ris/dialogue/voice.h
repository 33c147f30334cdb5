// Speech around the State Machine (thesis 3.3 with its Speech Recognition component): audio in, PocketSphinx
// constrained by the command language's grammar (language/grammar.h: the templates filled with the current
// dictionary, regenerated when a word is taught), the State Machine, and its reply spoken by espeak-ng. Audio that cannot be used, or that
// matches nothing in the grammar, sends the State Machine back to its initial state with a reply saying so.
#pragma once

#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "ris/core/config.h"
#include "ris/dialogue/state_machine.h"
#include "ris/language/grammar.h"
#include "ris/speech/audio.h"
#include "ris/speech/new_words.h"
#include "ris/speech/recognizer.h"
#include "ris/speech/synthesizer.h"

namespace ris::dialogue {

/// Words a person may teach beyond those the robot knows: a grammar-constrained recognizer hears only words in
/// its grammar, so a word must be here (or known) to be taught by voice. Colours, sizes, shapes, spatial words,
/// and the Token Test's "token" and "one".
const std::vector<std::string>& default_vocabulary();

/// Teaching a word the robot has never heard (speech/new_words.h): the teaching sentence's grammar offers the
/// domain's words (WordNet's colours, shapes, sizes and materials), each weighted by its prior; a teaching heard with
/// one is proposed to the person ("Did you say: this is a crimson one?"), then the next best. On no, the person is
/// asked to say the new word alone: heard among the domain's and English's most frequent words, the word alone
/// picks the sentence again from the teaching's audio (the sentence must hold one of its best hypotheses), and that
/// sentence is proposed. Then the person is asked to spell each new word.
struct NewWordParams {
  bool enabled = true;
  std::string wordnet_dir = speech::DomainLexicon::default_dir();
  speech::WordPriorParams prior;
  /// Each new word's prior is multiplied by this, in (0, 1]: lower keeps the recognizer from hearing one word as
  /// two new ones ("charcoal" as "charge fell"), or a known word as new ones ("circle" as "serge elm"). Chosen on
  /// en-us+f2 (of 60 new words, first try: 31 at 0.1, 32 at 0.01, 28 at 0.001) and on the known words' WER (ris
  /// experiment speech, flite slt: 4.69 % at 0.1, 0.78 % at 0.01 as without new words).
  double penalty = 0.01;
  int proposals = 1;            ///< Sentences proposed from the teaching as first heard [count], 1..10.
  /// Sentences proposed after the person said the new word alone [count], 0..10; 0 asks to spell at once.
  int repeat_proposals = 1;
  /// The word said alone is heard among the domain's words, the grammar's, and this many of English's most frequent
  /// words (the language model's unigrams) [count], 0..100000.
  int frequent_words = 5000;
  /// A frequent word outside the domain weighs its prior times this, in (0, 1].
  double outside_domain = 0.1;
  int word_alternatives = 5;    ///< Hypotheses of the word said alone the sentence may hold [count], 1..20.
  /// The teaching's new words also hold the adjectives (by WordNet) among the frequent words, outside the domain
  /// ("medium", which WordNet files under "moderate"), each at outside_domain times its prior.
  bool frequent_adjectives = true;
  int max_spelled_letters = 20; ///< [letters]
  /// A spelling is read back as the dictionary word nearest it (the domain's first, then the CMU dictionary's) when
  /// that word is within this distance [edits]; else, or when the person says no to it, as the letters heard (a
  /// name, an invented word).
  double spelling_match = 2.0;
  int spellings = 2;            ///< Spellings of one word before giving up [count].
  /// A spelling that is no word's exactly is heard again by a grammar of the words' spellings (those a word said
  /// alone may be), and the word it picks is offered first; false: the word nearest the letters by edit distance.
  bool word_spellings = true;

  template <class V>
  void fields(V& v) {
    v("enabled", enabled)("wordnet_dir", wordnet_dir)("prior_exponent", prior.exponent)("penalty", penalty)("proposals", proposals)(
        "max_spelled_letters", max_spelled_letters)("spelling_match", spelling_match)("spellings", spellings)(
        "repeat_proposals", repeat_proposals)("frequent_words", frequent_words)("outside_domain", outside_domain)(
        "word_alternatives", word_alternatives)("word_spellings", word_spellings)("frequent_adjectives", frequent_adjectives);
  }
  /// Throws InputError naming a value out of its range.
  void validate() const;
};

struct VoiceParams {
  speech::RecognizerParams recognizer;
  speech::Voice voice;                                   ///< The robot's.
  std::vector<std::string> vocabulary = default_vocabulary();
  int max_description_words = 4;                         ///< Words per description in the grammar [count].
  /// The spatial relations the grammar offers (their meaning is taught).
  std::vector<language::RelationWord> relations = language::default_relations();
  NewWordParams new_words;

  template <class V>
  void fields(V& v) {
    v("recognizer", recognizer)("voice", voice)("vocabulary", vocabulary)("max_description_words", max_description_words)(
        "relations", relations)("new_words", new_words);
  }
  nlohmann::json to_json() const { return config::to_json(*this); }
  static VoiceParams from_json(const nlohmann::json& j, const std::string& path = "voice_session") {
    return config::from_json<VoiceParams>(j, path);
  }
};

/// Where a new word's dialogue is.
enum class NewWordStage {
  none,        ///< No new word pending.
  proposing,   ///< "Did you say: this is a crimson one?": yes, or no for the next proposal.
  repeating,   ///< "Please say the new word alone." (or "words", as many as the sentence heard has): the new words.
  spelling,    ///< "Please spell the new word.": letters.
  confirming,  ///< "Did you say: this is a crimson one, crimson spelled c r i m s o n?": yes or no.
};
std::string to_string(NewWordStage s);

/// A word learned by voice: its spelling, the phones it is heard by, and where they came from ("cmudict", the
/// pronouncing dictionary; "espeak-ng", derived from the spelling).
struct LearnedWord {
  std::string word, phones, source;
};

/// One spoken exchange.
struct Exchange {
  speech::Recognition recognition;
  Turn turn;
  speech::Audio reply;  ///< turn.reply spoken.
  NewWordStage stage = NewWordStage::none;  ///< The new-word dialogue after this exchange.
  std::vector<LearnedWord> learned;         ///< New words this exchange taught (the robot acted and taught).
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
  ~VoiceSession();

  /// Called with each word learned by voice once the robot has taught it (e.g. grounding::Store::set_pronunciation).
  void on_learned(std::function<void(const LearnedWord&)> keep) { keep_ = std::move(keep); }
  NewWordStage stage() const;
  /// The sentence the pending question is about, as it would be taught (empty when no new word is pending): the
  /// proposal, or the sentence with the spelled word.
  std::vector<std::string> proposed() const;
  /// Ends a pending new-word dialogue with nothing taught (the person walked away); the commands' grammar is back.
  void cancel();
  /// While spelling or reading a spelling back: which new word of the sentence, (index, count), 0-based.
  std::pair<std::size_t, std::size_t> spelling_word() const;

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
  /// The domain's words the teaching sentence offers (those not already in the grammar), sorted.
  const std::vector<std::string>& new_words() const { return new_words_; }
  /// Words left out of the grammar because no pronunciation could be found or derived.
  const std::vector<std::string>& unpronounceable() const { return unpronounceable_; }
  std::string jsgf() const { return jsgf_; }
  /// The pronunciation the recognizer hears `word` by, or nullopt.
  std::optional<std::string> pronunciation(const std::string& word) const { return recognizer_.pronunciation(word); }

 private:
  void rebuild(std::vector<std::string> known);
  struct Pending;
  // The new-word dialogue's turns.
  Exchange propose(Exchange x);
  Exchange answer_proposal(Exchange x);
  Exchange repeated(Exchange x);
  Exchange spell_or_give_up(Exchange x);
  // The teaching's audio heard again by sentences that hold one of `alternatives` (a word, or words in order), the
  // rest of the description the grammar's words: for each alternative in its order, the best such sentence, up to
  // `n`; each a teaching, of a meaning not yet said no to.
  std::vector<std::vector<std::string>> sentences_holding(const std::vector<std::string>& alternatives, std::size_t n);
  Exchange spelled(Exchange x);
  Exchange answer_spelling(Exchange x);
  Exchange read_back(Exchange x);
  // Asks `question` at `stage` of the dialogue.
  Exchange ask(Exchange x, NewWordStage stage, std::string question);
  Exchange ask_spelling(Exchange x);
  Exchange teach_pending(Exchange x);
  Exchange give_up(Exchange&& x, const std::string& why);
  std::vector<std::size_t> new_positions(const std::vector<std::string>& words) const;
  // The grammar the recognizer decodes by: the commands', a spelling's, or a one-off one (the word said alone, the
  // teaching heard again, the words' spellings), set where it is used.
  enum class Grammar { commands, spelling, other };
  void use_grammar(Grammar g);
  // The grammar of the new word (or up to `n` new words) said alone.
  void use_alone_grammar(std::size_t n);
  StateMachine& machine_;
  std::function<std::vector<std::string>()> known_words_;
  VoiceParams params_;
  Pronunciations pronunciations_;
  speech::Recognizer recognizer_;
  speech::Synthesizer synthesizer_;
  std::vector<std::string> known_;  // the known words the grammar was built with
  std::vector<std::string> grammar_words_, unpronounceable_, new_words_;
  std::map<std::string, double> new_word_prior_;  // the domain's words (all of them) and their priors
  std::vector<std::string> domain_words_;          // the same words, sorted: what a spelling is matched to first
  std::string jsgf_;
  std::vector<std::string> jsgf_words_;             // every word of jsgf_
  std::map<std::string, double> jsgf_weights_;      // and their weights
  std::map<std::string, double> alone_prior_;       // what a word said alone may be: the domain's, the frequent words
  Grammar grammar_ = Grammar::commands;
  std::unique_ptr<Pending> pending_;
  std::function<void(const LearnedWord&)> keep_;
};

}  // namespace ris::dialogue
