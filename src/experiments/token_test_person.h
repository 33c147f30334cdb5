// The Token Test's person and examiner, shared by its parts (token_test.cpp, token_test_part6.cpp): internal.
#pragma once

#include <fmt/format.h>
#include <algorithm>
#include <functional>
#include <string>
#include <utility>

#include "ris/core/text.h"
#include "ris/dialogue/voice.h"
#include "ris/experiments/token_test.h"
#include "ris/language/language.h"
#include "ris/robot/sim_robot.h"
#include "ris/speech/audio.h"
#include "ris/speech/grammar.h"
#include "ris/speech/synthesizer.h"

namespace ris::experiments::detail {

// The person (and examiner): says each utterance by voice or as text, and answers the robot's confirmations.
class Person {
 public:
  Person(const TokenTestParams& p, dialogue::StateMachine& machine, dialogue::VoiceSession* voice, TokenTestResult& r)
      : p_(p), machine_(machine), voice_(voice), r_(r), language_(language::language_named(p.vocabulary.language)),
        yes_(said("yes")), no_(said("no")) {}

  // `english` (the templates' and the tokens' words) as the person says it, in their words and language.
  std::string said(const std::string& english) const { return language::say_in(language_, english, p_.vocabulary.words); }

  // Says one utterance, the `repeat`-th time (slower each time); returns the State Machine's turn.
  dialogue::Turn say(const std::string& text, int repeat = 0) {
    const int k = r_.utterances++;
    if (!voice_) return machine_.hear(text);
    speech::Audio audio = synth_.speak(text, repeat_voice(p_.voices[std::size_t(k) % p_.voices.size()], repeat, p_.repeat_slowdown));
    if (!p_.audio_dir.empty()) {
      const auto path = p_.audio_dir / fmt::format("{:03d}_person.wav", k);
      speech::write_wav(path, audio);
      audio = speech::read_wav(path);
    }
    const dialogue::Exchange x = voice_->hear(audio);
    const auto ref = speech::words_of(text);
    auto got = speech::words_of(x.recognition.text);
    for (auto& w : got)  // a spelling's letters: "letter_c" for "C"
      if (w.size() == 8 && w.rfind("letter_", 0) == 0) w = w.substr(7);
    r_.recognized_words += int(ref.size());
    r_.word_errors += speech::word_errors(ref, got);
    r_.audio_seconds += x.recognition.audio_seconds;
    r_.decode_seconds += x.recognition.decode_seconds;
    if (!p_.audio_dir.empty() && !x.reply.samples.empty())
      speech::write_wav(p_.audio_dir / fmt::format("{:03d}_robot.wav", k), x.reply);
    return x.turn;
  }

  // A command: said, confirmed with "yes" when the robot repeats it right, else "no" and said again, slower
  // (three tries). Returns the turn the robot acted on (acted false if it never did) and what it acted on.
  // `english` is the command in the templates' English words and the tokens' words; the person says it in their
  // own (TokenTestParams::vocabulary).
  std::pair<dialogue::Turn, std::string> command(const std::string& english) {
    const std::string text = said(english);
    const std::string expected = join_words(lowercase_words(text, "'", true));
    dialogue::Turn t;
    for (int attempt = 0; attempt < 3; ++attempt) {
      t = say(text, attempt);
      if (voice_ && voice_->stage() != dialogue::NewWordStage::none) {  // words the robot never heard
        std::string taught;
        t = converse(text, taught);
        if (t.acted) return done(attempt, t, taught);
        continue;
      }
      if (t.state == dialogue::State::confirming) {
        if (t.heard.text != expected) {
          // Heard wrong: "no", and say it again. A "no" misheard as "yes" makes the robot act on what it
          // misheard; that is what happened, and it is what gets scored.
          const std::string misheard = t.heard.text;
          const dialogue::Turn refused = say(no_);
          if (refused.acted) return done(attempt, refused, misheard);
          continue;
        }
        const std::string heard = t.heard.text;
        t = say(yes_);
        if (t.acted) return done(attempt, t, heard);
        continue;
      }
      if (t.acted) return done(attempt, t, t.heard.text);
    }
    return done(2, t, "");
  }

 private:
  // The robot's questions about words it has never heard: yes to the sentence meant (by what it teaches: "the disc
  // one" is "a disc one"), no to any other, and a word's letters when asked to spell it. Returns the last turn;
  // `taught` is the sentence said yes to.
  dialogue::Turn converse(const std::string& text, std::string& taught) {
    const auto meant = dialogue::parse_command(text, language::default_relations(), language_).descriptions;
    dialogue::Turn t;
    for (int question = 0; question < 12 && voice_->stage() != dialogue::NewWordStage::none; ++question) {
      if (voice_->stage() == dialogue::NewWordStage::spelling) {
        t = say(speech::spoken_letters(unknown_word(text, voice_->spelling_word())));
        continue;
      }
      if (voice_->stage() == dialogue::NewWordStage::repeating) {
        t = say(join_words(unknown_words(text)));  // "Please say the new word(s) alone."
        continue;
      }
      const std::string proposed = join_words(voice_->proposed());
      const bool right = dialogue::parse_command(proposed, language::default_relations(), language_).descriptions == meant;
      t = say(right ? yes_ : no_);
      if (right) taught = proposed;
    }
    return t;
  }

  // The `which.first`-th of the words of `text` the robot does not know (the last when it counts more new words
  // than there are).
  std::string unknown_word(const std::string& text, std::pair<std::size_t, std::size_t> which) const {
    const auto unknown = unknown_words(text);
    return unknown[std::min(which.first, unknown.size() - 1)];
  }
  // The words of `text` the robot does not know, in order; the last word when it knows them all.
  std::vector<std::string> unknown_words(const std::string& text) const {
    const auto& known = voice_->grammar_words();
    std::vector<std::string> unknown;
    for (const auto& w : speech::words_of(text))
      if (!std::binary_search(known.begin(), known.end(), w) && !language::reserved_word(w, language::default_relations()))
        unknown.push_back(w);
    if (unknown.empty()) unknown.push_back(speech::words_of(text).back());
    return unknown;
  }

  // The command's outcome after `attempt` + 1 tries: every try but the first was a repeat.
  std::pair<dialogue::Turn, std::string> done(int attempt, dialogue::Turn t, std::string heard) {
    r_.repeats += attempt;
    return {std::move(t), std::move(heard)};
  }

  const TokenTestParams& p_;
  dialogue::StateMachine& machine_;
  dialogue::VoiceSession* voice_;
  TokenTestResult& r_;
  language::Language language_;  // read once (a table may be a file)
  std::string yes_, no_;         // as the person says them
  speech::Synthesizer synth_;
};

// The State Machine's robot: the learning one during the training, the read-only one during the test.
struct Forward : dialogue::Robot {
  dialogue::Robot* to;
  explicit Forward(dialogue::Robot* r) : to(r) {}
  dialogue::Outcome teach(const std::vector<std::string>& w) override { return to->teach(w); }
  dialogue::Outcome touch(const std::vector<std::vector<std::string>>& d) override { return to->touch(d); }
  dialogue::Outcome imagine(const std::vector<std::string>& w) override { return to->imagine(w); }
  dialogue::Outcome act(const language::Order& o) override { return to->act(o); }
  dialogue::Outcome teach_relation(const language::RelationWord& r, const std::vector<language::NounPhrase>& refs) override {
    return to->teach_relation(r, refs);
  }
};

}  // namespace ris::experiments::detail

namespace ris::experiments::detail {

using Say = std::function<void(const std::string&)>;

/// Part 6's table: the test layout without its small tokens, the tokens free to be moved.
sim::TabletopScene part6_scene(const sim::TabletopScene& scene);

/// Training of the relations: each shown params.relation_demonstrations times, on tables of four large tokens of
/// their own (the camera of the test, carried to each table's height): the person moves a token where the
/// relation puts it and says so ("this is next to the red square"), and `teacher` learns it. `teacher` is left
/// in `full`.
void train_relations(const TokenTestParams& params, Person& person, robot::SimRobot& teacher, sim::SimWorld& full,
                     TokenTestResult& r, const Say& say);

/// A part 6 item: said (by `command`, which returns the turn and what was heard) in `scene` as it was, done by
/// `robot`, scored by the examiner; a wrong first presentation is given again on the layout reset (0.5 when
/// right then). `views`: keep the camera's view before and after. The robot is left in `rest`.
TokenTestAnswer act_item(const TokenTestItem& item, const std::function<std::pair<dialogue::Turn, std::string>()>& command,
                         robot::SimRobot& robot, const sim::TabletopScene& scene, const sim::CameraCalibration& calibration,
                         sim::SimWorld& rest, bool views);

}  // namespace ris::experiments::detail
