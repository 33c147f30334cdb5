#include "ris/dialogue/voice.h"

#include <algorithm>
#include <fmt/format.h>
#include <limits>
#include <set>
#include <utility>
#include <sstream>

#include "ris/core/error.h"
#include "ris/core/text.h"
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

std::string to_string(NewWordStage s) {
  switch (s) {
    case NewWordStage::none: return "none";
    case NewWordStage::proposing: return "proposing";
    case NewWordStage::repeating: return "repeating";
    case NewWordStage::spelling: return "spelling";
    case NewWordStage::confirming: return "confirming";
  }
  return "?";
}

void NewWordParams::validate() const {
  if (proposals < 1 || proposals > 10) throw InputError(fmt::format("new words: proposals = {} must be in 1..10", proposals));
  if (repeat_proposals < 0 || repeat_proposals > 10)
    throw InputError(fmt::format("new words: repeat_proposals = {} must be in 0..10", repeat_proposals));
  if (frequent_words < 0 || frequent_words > 100000)
    throw InputError(fmt::format("new words: frequent_words = {} must be in 0..100000", frequent_words));
  if (!(outside_domain > 0.0 && outside_domain <= 1.0))
    throw InputError(fmt::format("new words: outside_domain = {} must be in (0, 1]", outside_domain));
  if (word_alternatives < 1 || word_alternatives > 20)
    throw InputError(fmt::format("new words: word_alternatives = {} must be in 1..20", word_alternatives));
  if (max_spelled_letters < 2 || max_spelled_letters > 40)
    throw InputError(fmt::format("new words: max_spelled_letters = {} must be in 2..40", max_spelled_letters));
  if (!(spelling_match >= 0.0)) throw InputError(fmt::format("new words: spelling_match = {} must be >= 0 [edits]", spelling_match));
  if (spellings < 1 || spellings > 5) throw InputError(fmt::format("new words: spellings = {} must be in 1..5", spellings));
  if (!(penalty > 0.0 && penalty <= 1.0)) throw InputError(fmt::format("new words: penalty = {} must be in (0, 1]", penalty));
  if (!(prior.exponent >= 0.0 && prior.exponent <= 1.0))
    throw InputError(fmt::format("new words: prior_exponent = {} must be in [0, 1]", prior.exponent));
}

// A teaching heard with new words, while the person confirms or spells them.
struct VoiceSession::Pending {
  std::vector<std::string> words;            // the sentence as it now stands
  std::vector<std::size_t> positions;        // where its new words are
  std::vector<std::vector<std::string>> proposals;  // the sentences to propose, best first
  std::size_t proposal = 0;                  // the one proposed
  speech::Audio audio;                       // the teaching as said, heard again after the word alone
  std::set<std::vector<std::vector<std::string>>> rejected;  // the meanings the person said no to
  bool repeated = false;                     // the person was asked to say the new word alone
  std::size_t alone_words = 0;               // and said this many (as best heard)
  speech::Audio audio_said;                  // the person's last answer
  std::size_t spelling_at = 0;               // the new word being spelled (an index into positions)
  int spellings = 0;                         // of that word
  std::string spelled;                       // the word offered for the last spelling
  std::string letters;                       // the letters heard, when a dictionary word was offered for them
  NewWordStage stage = NewWordStage::proposing;
};

VoiceSession::VoiceSession(StateMachine& machine, std::function<std::vector<std::string>()> known_words, VoiceParams params,
                           Pronunciations pronunciations)
    : machine_(machine), known_words_(std::move(known_words)), params_(std::move(params)),
      pronunciations_(std::move(pronunciations)), recognizer_(params_.recognizer) {
  params_.voice.validate();
  if (params_.new_words.enabled) {
    params_.new_words.validate();
    const speech::DomainLexicon& lexicon = params_.new_words.wordnet_dir == speech::DomainLexicon::default_dir()
                                               ? speech::DomainLexicon::wordnet()
                                               : speech::DomainLexicon(params_.new_words.wordnet_dir);
    // The domain's words the dictionary pronounces, of three letters or more (not "au", "am": symbols of elements), none the templates' own.
    std::vector<std::string> words;
    for (const auto& w : lexicon.words())
      if (w.size() >= 3 && recognizer_.has_word(w) && !language::reserved_word(w, params_.relations)) words.push_back(w);
    if (!words.empty()) new_word_prior_ = speech::word_priors(words, params_.new_words.prior);
    // A word said alone: the domain's, or one of English's most frequent (weighed down).
    if (params_.new_words.repeat_proposals > 0 || params_.new_words.word_spellings) {
      std::set<std::string> alone(words.begin(), words.end());
      std::set<std::string> outside;
      if (params_.new_words.frequent_words > 0)
        for (auto& w : speech::frequent_words(params_.new_words.frequent_words, params_.new_words.prior.language_model))
          if (w.size() >= 3 && !alone.count(w) && recognizer_.has_word(w) && !language::reserved_word(w, params_.relations))
            outside.insert(w);
      alone.insert(outside.begin(), outside.end());
      if (!alone.empty()) alone_prior_ = speech::word_priors({alone.begin(), alone.end()}, params_.new_words.prior);
      for (const auto& w : outside) alone_prior_[w] *= params_.new_words.outside_domain;
      // The frequent adjectives in the teaching, weighed as the domain's are (their share of the domain's mass).
      if (params_.new_words.frequent_adjectives && !new_word_prior_.empty()) {
        const auto& [w0, p0] = *new_word_prior_.begin();
        const double scale = p0 / alone_prior_.at(w0);
        for (const auto& w : outside)
          if (lexicon.adjective(w)) new_word_prior_[w] = std::min(1.0, alone_prior_.at(w) * scale);
      }
    }
    domain_words_ = std::move(words);
    recognizer_.add_words(speech::letter_pronunciations());  // the spelling grammar's
  }
  refresh_grammar();
}

VoiceSession::~VoiceSession() = default;

NewWordStage VoiceSession::stage() const { return pending_ ? pending_->stage : NewWordStage::none; }

std::pair<std::size_t, std::size_t> VoiceSession::spelling_word() const {
  if (!pending_ || pending_->stage == NewWordStage::proposing) return {0, 0};
  return {pending_->spelling_at, pending_->positions.size()};
}

namespace {

// `word` put at `at` of a teaching, with "a" or "an" before it by its first letter (as the parser takes them).
void put_word(std::vector<std::string>& words, std::size_t at, const std::string& word) {
  words.at(at) = word;
  if (at > 0 && (words[at - 1] == "a" || words[at - 1] == "an"))
    words[at - 1] = !word.empty() && std::string("aeiou").find(word[0]) != std::string::npos ? "an" : "a";
}

}  // namespace

std::vector<std::string> VoiceSession::proposed() const {
  if (!pending_) return {};
  const Pending& p = *pending_;
  if (p.stage == NewWordStage::proposing) return p.proposals[p.proposal];
  auto words = p.words;
  if (p.stage == NewWordStage::confirming) put_word(words, p.positions[p.spelling_at], p.spelled);
  return words;
}

void VoiceSession::cancel() {
  pending_.reset();
  use_grammar(Grammar::commands);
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
  // The new words: a teaching may hold any of the domain's words not in the grammar, each weighed by its prior
  // ("a" before one of a consonant sound, "an" before one of a vowel, by its first phone).
  new_words_.clear();
  std::map<std::string, double> weights;
  const std::set<std::string> in_grammar(all.begin(), all.end());
  std::vector<std::string> consonant, vowel, known_vowel;
  // A new word that sounds like a word of the grammar (within a near phone: "wan" and "one") would be heard for it.
  // Not the plurals: no teaching holds one ("bronze" is not "browns").
  std::set<std::string> plurals;
  for (const auto& w : grammar_words_) plurals.insert(language::plural_of(w));
  for (const auto& w : grammar_words_) plurals.erase(w);
  std::vector<std::vector<std::string>> grammar_phones;
  for (const auto& w : all)
    if (const auto phones = recognizer_.pronunciation(w); phones && !plurals.count(w))
      grammar_phones.push_back(speech::split_phones(*phones));
  auto sounds_known = [&](const std::string& phones) {
    const auto p = speech::split_phones(phones);
    for (const auto& g : grammar_phones)
      if (std::abs(double(g.size()) - double(p.size())) <= 1.0 && speech::phone_distance(p, g) <= 0.5) return true;
    return false;
  };
  for (const auto& [w, p] : new_word_prior_) {
    if (in_grammar.count(w)) continue;
    const auto phones = recognizer_.pronunciation(w);
    if (!phones || sounds_known(*phones)) continue;
    new_words_.push_back(w);
    weights[w] = p * params_.new_words.penalty;
    (std::string("AEIOU").find((*phones)[0]) != std::string::npos ? vowel : consonant).push_back(w);
  }
  for (const auto& w : grammar_words_)
    if (std::string("aeiou").find(w[0]) != std::string::npos) known_vowel.push_back(w);
  if (!new_words_.empty()) {
    auto alternatives = [](const std::vector<std::string>& v) {
      std::string out;
      for (const auto& w : v) out += (out.empty() ? "" : " | ") + w;
      return out;
    };
    std::string rules, an, first_c = "<word>";
    if (!consonant.empty()) rules += "<ris_new_c> = " + alternatives(consonant) + ";\n", first_c += " | <ris_new_c>";
    if (!vowel.empty()) rules += "<ris_new_v> = " + alternatives(vowel) + ";\n";
    std::string any = "<word>" + std::string(consonant.empty() ? "" : " | <ris_new_c>") + (vowel.empty() ? "" : " | <ris_new_v>");
    if (!known_vowel.empty() || !vowel.empty())
      an = " | an (" + (known_vowel.empty() ? std::string() : alternatives(known_vowel) + (vowel.empty() ? "" : " | ")) +
           (vowel.empty() ? "" : "<ris_new_v>") + ")";
    rules += fmt::format("<ris_any> = {};\n<ris_teach_new> = this is (a ({}){} | the <ris_any>) <ris_any>* [one | token];\n",
                         any, first_c, an);
    const auto at = jsgf_.find("public <command>");
    if (at == std::string::npos) throw EnvironmentError("speech: the command grammar has no public <command>");
    jsgf_.insert(at, "public <ris_voice> = <command> | <ris_teach_new>;\n");
    jsgf_ += rules;
    all.insert(all.end(), new_words_.begin(), new_words_.end());
  }
  recognizer_.set_grammar(jsgf_, all, weights);
  jsgf_words_ = std::move(all);
  jsgf_weights_ = std::move(weights);
  grammar_ = Grammar::commands;
}

void VoiceSession::use_grammar(Grammar g) {
  if (g == grammar_) return;
  switch (g) {
    case Grammar::commands: recognizer_.set_grammar(jsgf_, jsgf_words_, jsgf_weights_); break;
    case Grammar::spelling:
      recognizer_.set_grammar(speech::spelling_jsgf(params_.new_words.max_spelled_letters), speech::letter_words());
      break;
    case Grammar::other: return;  // a one-off grammar is set where it is used
  }
  grammar_ = g;
}

void VoiceSession::use_alone_grammar(std::size_t n) {
  // 1 to n words, each the domain's, a frequent one, or the grammar's. Several words each cost the new-word penalty
  // too: a grammar of several without it heard one word as two ("bronze" as "draw nice", "scarlet" as "dollar
  // lead").
  std::map<std::string, double> weights = alone_prior_;
  double smallest = 1.0;
  for (const auto& [w, p] : weights) smallest = std::min(smallest, p);
  for (const auto& w : grammar_words_) weights.emplace(w, smallest);
  if (n > 1)
    for (auto& [w, p] : weights) p *= params_.new_words.penalty;
  std::vector<std::string> words;
  std::string alternatives;
  for (const auto& [w, p] : weights) {
    words.push_back(w);
    alternatives += (alternatives.empty() ? "" : " | ") + w;
  }
  std::string sequence = "<ris_word>";
  for (std::size_t i = 1; i < n; ++i) sequence += " [<ris_word>";
  sequence += std::string(n - 1, ']');
  recognizer_.set_grammar(
      fmt::format("#JSGF V1.0;\ngrammar alone;\npublic <ris_alone> = {};\n<ris_word> = {};\n", sequence, alternatives), words,
      weights);
  grammar_ = Grammar::other;
}

std::vector<std::size_t> VoiceSession::new_positions(const std::vector<std::string>& words) const {
  std::vector<std::size_t> out;
  if (new_words_.empty() || words.size() < 3 || words[0] != "this" || words[1] != "is") return out;
  // The domain's words the grammar lacks, and any other word it lacks (one said alone: "medium").
  for (std::size_t i = 2; i < words.size(); ++i)
    if (std::binary_search(new_words_.begin(), new_words_.end(), words[i]) ||
        (!std::binary_search(grammar_words_.begin(), grammar_words_.end(), words[i]) &&
         !language::reserved_word(words[i], params_.relations)))
      out.push_back(i);
  return out;
}

speech::Recognition VoiceSession::recognize(const speech::Audio& audio) {
  // A word taught since the last utterance (by voice, by text, by another program) joins the grammar first.
  if (known_words_)
    if (auto now = known_words_(); now != known_) rebuild(std::move(now));
  return recognizer_.recognize(audio);
}

Exchange VoiceSession::hear(const speech::Audio& audio) {
  Exchange x;
  if (pending_) {
    x.recognition = recognizer_.recognize(audio);
    pending_->audio_said = audio;
    // A word said alone that none of the words fits: on to its spelling.
    if (pending_->stage == NewWordStage::repeating && x.recognition.status == speech::RecognitionStatus::no_match)
      return spell_or_give_up(std::move(x));
    if (x.recognition.status != speech::RecognitionStatus::recognized)
      return give_up(std::move(x), "I could not hear that (" + x.recognition.message + ")");
    switch (pending_->stage) {
      case NewWordStage::proposing: return answer_proposal(std::move(x));
      case NewWordStage::repeating: return repeated(std::move(x));
      case NewWordStage::spelling: return spelled(std::move(x));
      case NewWordStage::confirming: return answer_spelling(std::move(x));
      case NewWordStage::none: break;
    }
  }
  x.recognition = recognize(audio);
  switch (x.recognition.status) {
    case speech::RecognitionStatus::recognized:
      // A teaching of new words is proposed; so is any teaching when the State Machine confirms: on "no" the next
      // best teaching is proposed, not the same audio asked for again.
      // (Not while the State Machine waits for its own yes or no.)
      if (!new_words_.empty() && machine_.state() == State::initial &&
          (!new_positions(speech::words_of(x.recognition.text)).empty() ||
           (machine_.confirms() &&
            parse_command(x.recognition.text, params_.relations, machine_.language()).kind == CommandKind::teach))) {
        Exchange proposed = propose(std::move(x));
        if (pending_) {
          pending_->audio = audio;
          return proposed;
        }
        x = std::move(proposed);  // nothing to propose: the State Machine hears it as it is
      }
      x.turn = machine_.hear(x.recognition.text);
      break;
    case speech::RecognitionStatus::rejected_audio: x.turn = machine_.rejected(x.recognition.message); break;
    case speech::RecognitionStatus::no_match:
    case speech::RecognitionStatus::out_of_grammar: x.turn = machine_.rejected("I heard no command I know"); break;
    case speech::RecognitionStatus::unsure: x.turn = machine_.rejected("I am not sure what I heard"); break;
  }
  x.reply = say(x.turn.reply);
  return x;
}

namespace {

// "c r i m s o n"
std::string letters_of(const std::string& word) {
  std::string out;
  for (char c : word) out += (out.empty() ? "" : " ") + std::string(1, c);
  return out;
}

}  // namespace

Exchange VoiceSession::propose(Exchange x) {
  auto p = std::make_unique<Pending>();
  p->words = speech::words_of(x.recognition.text);
  p->positions = new_positions(p->words);
  // The proposals: the best sentence, then the next best teachings (of new words or not: a known word may have
  // been heard as new ones), each meaning once.
  std::set<std::vector<std::vector<std::string>>> seen;
  auto add = [&](const std::vector<std::string>& words) {
    const Command c = parse_command(join_words(words), params_.relations, machine_.language());
    if (c.kind != CommandKind::teach) return;
    if (seen.insert(c.descriptions).second) p->proposals.push_back(words);
  };
  add(p->words);
  const auto n = std::size_t(params_.new_words.proposals);
  for (const auto& s : recognizer_.next_best(int(n) * 4)) {
    if (p->proposals.size() >= n) break;
    add(speech::words_of(s));
  }
  if (p->proposals.empty()) return x;  // no teaching the templates parse (e.g. more words than a description holds)
  p->words = p->proposals.front();     // what is spelled, when it comes to that
  p->positions = new_positions(p->words);
  std::string question = fmt::format("Did you say: {}?", join_words(p->proposals.front()));
  pending_ = std::move(p);
  x.turn.heard = parse_command(x.recognition.text, params_.relations, machine_.language());
  return ask(std::move(x), NewWordStage::proposing, std::move(question));
}

Exchange VoiceSession::ask(Exchange x, NewWordStage stage, std::string question) {
  pending_->stage = stage;
  x.turn.state = State::confirming;  // the State Machine waits: it has not heard the teaching yet
  x.turn.reply = std::move(question);
  x.stage = stage;
  x.reply = say(x.turn.reply);
  return x;
}

Exchange VoiceSession::answer_proposal(Exchange x) {
  Pending& p = *pending_;
  const auto words = speech::words_of(x.recognition.text);
  if (words == std::vector<std::string>{"yes"}) {
    p.words = p.proposals[p.proposal];
    p.positions = new_positions(p.words);
    return teach_pending(std::move(x));
  }
  if (words != std::vector<std::string>{"no"}) return give_up(std::move(x), "I expected yes or no, and heard '" + x.recognition.text + "'");
  p.rejected.insert(parse_command(join_words(p.proposals[p.proposal]), params_.relations, machine_.language()).descriptions);
  if (++p.proposal < p.proposals.size())
    return ask(std::move(x), NewWordStage::proposing, fmt::format("Did you say: {}?", join_words(p.proposals[p.proposal])));
  if (!p.repeated && params_.new_words.repeat_proposals > 0 && !alone_prior_.empty()) {
    p.repeated = true;
    // As many words as the sentence heard has new ones (at least one).
    const std::size_t n = std::clamp<std::size_t>(p.positions.size(), 1, std::size_t(params_.max_description_words));
    use_alone_grammar(n);
    return ask(std::move(x), NewWordStage::repeating, n == 1 ? "Please say the new word alone." : "Please say the new words alone.");
  }
  return spell_or_give_up(std::move(x));
}

Exchange VoiceSession::spell_or_give_up(Exchange x) {
  Pending& p = *pending_;
  // No new word heard (a known word heard for it: "brown" for "bronze"): the description's last word is spelled.
  if (p.positions.empty())
    for (std::size_t i = p.words.size(); i-- > 2;)
      if (p.words[i] != "one" && p.words[i] != "token" && !language::reserved_word(p.words[i], params_.relations)) {
        p.positions = {i};
        break;
      }
  if (p.positions.empty()) return give_up(std::move(x), "All right, I will not");  // no word to spell
  p.spelling_at = 0;
  p.spellings = 0;
  return ask_spelling(std::move(x));
}

std::vector<std::vector<std::string>> VoiceSession::sentences_holding(const std::vector<std::string>& alternatives, std::size_t n) {
  const Pending& p = *pending_;
  // The rest of the description: the grammar's words only. A new word heard before (the one wrong) would fit the
  // audio where the alternative must go, and the search, following it, found no sentence at all.
  const auto word_rule = jsgf_.find("\n<word> = ");
  if (word_rule == std::string::npos) throw EnvironmentError("speech: the command grammar has no <word> rule");
  std::string rules = jsgf_.substr(word_rule + 1, jsgf_.find(";\n", word_rule) - word_rule);
  std::set<std::string> words(grammar_words_.begin(), grammar_words_.end());
  for (const char* w : {"this", "is", "a", "an", "the", "one", "token"}) words.insert(w);
  std::vector<std::vector<std::string>> out;
  std::set<std::vector<std::vector<std::string>>> seen = p.rejected;
  // For each alternative in its order, the teaching's audio heard again by sentences that hold it (costing nothing
  // there: it was weighed where it was heard); the best of them that is a teaching of a meaning not yet said no to.
  for (const auto& a : alternatives) {
    if (out.size() >= n) break;
    const auto said = speech::words_of(a);
    if (said.empty()) continue;
    std::set<std::string> all = words;
    std::map<std::string, double> weights = jsgf_weights_;
    for (const auto& w : said) {
      all.insert(w);
      weights.erase(w);
    }
    // Up to max_description_words - 1 words on either side, as a description holds.
    std::string around;
    for (int i = 1; i < params_.max_description_words; ++i) around += "[<word> ";
    around += std::string(around.empty() ? 0 : std::size_t(params_.max_description_words - 1), ']');
    const std::string jsgf =
        fmt::format("#JSGF V1.0;\ngrammar again;\npublic <ris_again> = this is (a | an | the) {0} {1} {0} [one | token];\n{2}\n",
                    around, a, rules);
    std::map<std::string, double> used;
    for (const auto& w : all)
      if (const auto it = weights.find(w); it != weights.end()) used.insert(*it);
    recognizer_.set_grammar(jsgf, {all.begin(), all.end()}, used);
    grammar_ = Grammar::other;  // the commands' is set again below
    const speech::Recognition r = recognizer_.recognize(p.audio);
    if (r.status != speech::RecognitionStatus::recognized) continue;
    std::vector<std::string> heard = {r.text};
    for (auto& h : recognizer_.next_best(8)) heard.push_back(std::move(h));
    for (const auto& h : heard) {
      const Command c = parse_command(h, params_.relations, machine_.language());
      if (c.kind != CommandKind::teach || !seen.insert(c.descriptions).second) continue;
      auto sentence = speech::words_of(h);
      if (sentence.size() > 3) put_word(sentence, 3, sentence[3]);  // "a lock", as heard "an lock"
      out.push_back(std::move(sentence));
      break;
    }
  }
  use_grammar(Grammar::commands);
  return out;
}

Exchange VoiceSession::repeated(Exchange x) {
  Pending& p = *pending_;
  // The word said alone, and the next best hypotheses of it.
  std::vector<std::string> alone = {x.recognition.text};
  p.alone_words = speech::words_of(x.recognition.text).size();
  for (auto& h : recognizer_.next_best(params_.new_words.word_alternatives - 1)) alone.push_back(std::move(h));
  auto proposals = sentences_holding(alone, std::size_t(params_.new_words.repeat_proposals));
  if (proposals.empty()) return spell_or_give_up(std::move(x));
  p.proposals = std::move(proposals);
  p.proposal = 0;
  p.words = p.proposals.front();
  p.positions = new_positions(p.words);
  return ask(std::move(x), NewWordStage::proposing, fmt::format("Did you say: {}?", join_words(p.proposals.front())));
}

Exchange VoiceSession::ask_spelling(Exchange x) {
  const Pending& p = *pending_;
  use_grammar(Grammar::spelling);
  return ask(std::move(x), NewWordStage::spelling,
             p.positions.size() == 1 ? std::string("Please spell the new word.")
                                     : fmt::format("Please spell new word {} of {}.", p.spelling_at + 1, p.positions.size()));
}

Exchange VoiceSession::spelled(Exchange x) {
  Pending& p = *pending_;
  // The letters heard, and the next best spellings: the dictionary word nearest any of them.
  std::vector<std::string> heard = {speech::spelled_word(x.recognition.text)};
  for (const auto& s : recognizer_.next_best(4)) heard.push_back(speech::spelled_word(s));
  speech::SpellingMatch best{"", std::numeric_limits<double>::infinity()};
  for (const auto& h : heard) {
    if (h.empty()) continue;
    auto m = speech::nearest_spelling(h, domain_words_);
    if (m.word.empty() || m.distance > params_.new_words.spelling_match) m = speech::nearest_spelling(h, speech::PronouncingDictionary::cmu().words());
    if (!m.word.empty() && m.distance < best.distance) best = m;
  }
  bool matched = !best.word.empty() && best.distance <= params_.new_words.spelling_match;
  // Letters near no word: the spelling heard again by a grammar of the words' spellings (the domain's, the frequent
  // ones): the acoustics choose among words, where the letters' edit distance found none.
  if (params_.new_words.word_spellings && !matched && !alone_prior_.empty()) {
    std::string alternatives;
    for (const auto& [w, prior] : alone_prior_) {
      if (!std::all_of(w.begin(), w.end(), [](char c) { return c >= 'a' && c <= 'z'; })) continue;
      std::string letters;
      for (char c : w) letters += (letters.empty() ? "letter_" : " letter_") + std::string(1, c);
      alternatives += (alternatives.empty() ? "" : " | ") + letters;
    }
    recognizer_.set_grammar(
        fmt::format("#JSGF V1.0;\ngrammar words_spelled;\npublic <ris_spelled> = {};\n", alternatives), speech::letter_words());
    grammar_ = Grammar::other;  // the commands' is set below
    const auto again = recognizer_.recognize(p.audio_said);
    if (const auto w = speech::spelled_word(again.text); again.status == speech::RecognitionStatus::recognized && !w.empty()) {
      best = {w, speech::spelling_distance(heard.front(), w)};
      matched = true;
    }
  }
  p.spelled = matched ? best.word : heard.front();
  p.letters = matched && best.word != heard.front() ? heard.front() : std::string();
  if (p.spelled.empty()) return give_up(std::move(x), "I heard no letters");
  use_grammar(Grammar::commands);
  // The sentence heard again with the word spelled, when the person said one new word alone but the sentence holds
  // more: the rest of it may have been heard wrong around the new word ("this is a heck satin one" for "this is a
  // hexagon one").
  if (p.positions.size() > 1 && p.alone_words == 1 && recognizer_.has_word(p.spelled)) {
    const auto sentences = sentences_holding({p.spelled}, 1);
    if (!sentences.empty() && new_positions(sentences.front()).size() == 1) {
      p.words = sentences.front();
      p.positions = new_positions(p.words);
      p.spelling_at = 0;
    }
  }
  return read_back(std::move(x));
}

Exchange VoiceSession::read_back(Exchange x) {
  pending_->stage = NewWordStage::confirming;  // proposed() reads the spelled word in
  const Pending& p = *pending_;
  return ask(std::move(x), NewWordStage::confirming,
             fmt::format("Did you say: {}, with {} spelled {}?", join_words(proposed()), p.spelled, letters_of(p.spelled)));
}

Exchange VoiceSession::answer_spelling(Exchange x) {
  Pending& p = *pending_;
  const auto words = speech::words_of(x.recognition.text);
  if (words == std::vector<std::string>{"yes"}) {
    put_word(p.words, p.positions[p.spelling_at], p.spelled);
    if (++p.spelling_at < p.positions.size()) {
      p.spellings = 0;
      return ask_spelling(std::move(x));
    }
    return teach_pending(std::move(x));
  }
  if (words != std::vector<std::string>{"no"}) return give_up(std::move(x), "I expected yes or no, and heard '" + x.recognition.text + "'");
  if (!p.letters.empty()) {  // not the dictionary's word: the letters as they were heard (a name, an invented word)
    p.spelled = std::exchange(p.letters, std::string());
    return read_back(std::move(x));
  }
  if (++p.spellings >= params_.new_words.spellings) return give_up(std::move(x), "I could not learn the new word");
  return ask_spelling(std::move(x));
}

Exchange VoiceSession::teach_pending(Exchange x) {
  Pending p = std::move(*pending_);
  pending_.reset();
  use_grammar(Grammar::commands);
  // The new words' pronunciations: the dictionary's, else derived from the spelling.
  std::vector<LearnedWord> learned;
  std::vector<std::pair<std::string, std::string>> add;
  for (auto i : p.positions) {
    const auto& w = p.words[i];
    if (auto phones = recognizer_.pronunciation(w)) {
      learned.push_back({w, *phones, "cmudict"});
    } else if (auto derived = speech::Recognizer::pronounce(w)) {
      learned.push_back({w, *derived, "espeak-ng"});
      add.emplace_back(w, *derived);
    } else {
      return give_up(std::move(x), "I cannot pronounce '" + w + "'");
    }
  }
  if (!add.empty()) recognizer_.add_words(add);
  // The person confirmed the sentence: the State Machine hears it, and the confirmation.
  const std::string text = join_words(p.words);
  Turn t = machine_.hear(text);
  if (machine_.state() == State::confirming) t = machine_.hear("yes");
  x.turn = std::move(t);
  if (x.turn.acted && x.turn.outcome.ok) {
    for (const auto& l : learned)
      if (keep_) keep_(l);
    x.learned = std::move(learned);
  }
  x.stage = NewWordStage::none;
  x.reply = say(x.turn.reply);
  return x;
}

Exchange VoiceSession::give_up(Exchange&& heard, const std::string& why) {
  Exchange x = std::move(heard);  // `why` may be made of it: taken by reference, moved here
  pending_.reset();
  use_grammar(Grammar::commands);
  // The State Machine never left its initial state: the teaching was not passed on.
  x.turn = Turn{};
  x.turn.heard.text = x.recognition.text;
  x.turn.state = machine_.state();
  x.turn.reply = why + ". Please teach it again.";
  x.stage = NewWordStage::none;
  x.reply = say(x.turn.reply);
  return x;
}

speech::Audio VoiceSession::say(const std::string& text) const {
  if (text.empty()) return {};
  return synthesizer_.speak(text, params_.voice);
}

}  // namespace ris::dialogue
