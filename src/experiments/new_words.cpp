#include "ris/experiments/new_words.h"

#include <algorithm>
#include <chrono>
#include <fmt/format.h>
#include <opencv2/imgproc.hpp>
#include <set>

#include "ris/core/error.h"
#include "ris/core/text.h"
#include "ris/dialogue/state_machine.h"
#include "ris/experiments/report_files.h"
#include "ris/experiments/speech_eval.h"
#include "ris/speech/grammar.h"
#include "ris/speech/new_words.h"
#include "ris/speech/pronunciation.h"

namespace ris::experiments {

const std::vector<std::string>& published_new_words() {
  static const std::vector<std::string> w = {
      // colours
      "crimson", "scarlet", "maroon", "teal", "turquoise", "violet", "lavender", "beige", "ivory", "amber", "indigo",
      "magenta", "cyan", "olive", "navy", "coral", "salmon", "khaki", "golden", "silver", "bronze", "copper", "emerald",
      "charcoal",
      // shapes
      "disc", "oval", "ring", "hexagon", "pentagon", "octagon", "diamond", "triangle", "rectangle", "star", "heart",
      "crescent", "cylinder", "cube",
      // sizes
      "tiny", "huge", "giant", "enormous", "miniature", "massive", "jumbo", "medium", "petite", "gigantic",
      // materials
      "wooden", "metal", "plastic", "glass", "paper", "rubber", "steel", "cotton", "leather", "stone", "ceramic", "velvet"};
  return w;
}

void NewWordsParams::validate() const {
  for (const auto& v : voices) v.validate();
  if (words.empty()) throw InputError("new words: no word to teach");
  for (const auto& w : words)
    if (!speech::speakable(w)) throw InputError(fmt::format("new words: '{}' must be lower-case letters", printable(w)));
  if (max_questions < 1 || max_questions > 20)
    throw InputError(fmt::format("new words: max_questions = {} must be in 1..20", max_questions));
  enrollment.validate();
  session.new_words.validate();
}

int NewWordsVoiceScore::within(int tries) const {
  return int(std::count_if(words.begin(), words.end(),
                           [&](const WordTeaching& w) { return w.right() && w.learned_on_try >= 1 && w.learned_on_try <= tries; }));
}
int NewWordsVoiceScore::learned_right() const {
  return int(std::count_if(words.begin(), words.end(), [](const WordTeaching& w) { return w.right(); }));
}
int NewWordsVoiceScore::learned_wrong() const {
  return int(std::count_if(words.begin(), words.end(), [](const WordTeaching& w) { return !w.learned.empty() && !w.right(); }));
}
double NewWordsVoiceScore::command_wer() const {
  int n = 0, e = 0;
  for (const auto& w : words) n += w.command_words, e += w.command_errors;
  return n ? double(e) / n : 0.0;
}
double NewWordsVoiceScore::learned_command_wer() const {
  int n = 0, e = 0;
  for (const auto& w : words)
    if (w.right()) n += w.command_words, e += w.command_errors;
  return n ? double(e) / n : 0.0;
}
double NewWordsVoiceScore::teach_real_time_factor() const {
  double a = 0, d = 0;
  for (const auto& w : words) a += w.teach_audio_seconds, d += w.teach_decode_seconds;
  return a > 0 ? d / a : 0.0;
}

namespace {

// The robot taught: it keeps what it was taught and touches anything.
class Learner : public dialogue::Robot {
 public:
  dialogue::Outcome teach(const std::vector<std::string>& words) override {
    taught.insert(words.begin(), words.end());
    last = words;
    return {true, "I learned " + join_words(words)};
  }
  dialogue::Outcome touch(const std::vector<std::vector<std::string>>&) override { return {true, "I touched it"}; }
  dialogue::Outcome imagine(const std::vector<std::string>&) override { return {true, "I imagined it"}; }
  std::set<std::string> taught;
  std::vector<std::string> last;
};

// "a crimson", "an amber": by the word's first sound (the dictionary's first phone), as a person says it.
std::string article_for(const std::string& word) {
  const auto phones = speech::PronouncingDictionary::cmu().pronunciations(word);
  const bool vowel = !phones.empty() ? std::string("AEIOU").find(phones.front()[0]) != std::string::npos
                                     : std::string("aeiou").find(word[0]) != std::string::npos;
  return vowel ? "an" : "a";
}

}  // namespace

NewWordsResult run_new_words(const NewWordsParams& params_in, const std::function<void(const std::string&)>& progress) {
  NewWordsParams params = params_in;
  if (params.voices.empty()) params.voices = held_out_voices();
  params.validate();
  const auto t0 = std::chrono::steady_clock::now();
  auto say = timed_progress(progress);
  NewWordsResult r;
  r.params = params;
  speech::Synthesizer synthesizer;
  const std::vector<std::string> vocabulary = params.session.vocabulary;
  for (const auto& w : params.words)
    if (std::find(vocabulary.begin(), vocabulary.end(), w) != vocabulary.end())
      throw InputError(fmt::format("new words: '{}' is in the preset vocabulary already", w));
  const ScratchModels scratch;
  for (std::size_t index = 0; index < params.voices.size(); ++index) {
    const auto& voice = params.voices[index];
    NewWordsVoiceScore score;
    score.voice = voice;
    // The voice enrolls on the robot's words, never on the words it will teach.
    score.enrollment = enroll_person(params.enrollment, {voice}, vocabulary, {}, params.words,
                                     scratch(fmt::format("{}-{}", index, voice.name)), voice.name);
    dialogue::VoiceParams heard_by = params.session;
    if (score.enrollment.utterances > 0) {
      heard_by.recognizer.model_dir = score.enrollment.model_dir.string();
      say(fmt::format("{} enrolled: {} prompts, {} aligned, adapted by {}", voice.name, score.enrollment.utterances,
                      score.enrollment.aligned, score.enrollment.method));
    }
    Learner robot;
    dialogue::StateMachine machine(robot);  // the thesis' confirmation on
    dialogue::VoiceSession session(machine, [&robot] { return std::vector<std::string>(robot.taught.begin(), robot.taught.end()); },
                                   heard_by);
    for (const auto& word : params.words) {
      WordTeaching t;
      t.word = word;
      const std::string sentence = "this is " + article_for(word) + " " + word + " one";
      const auto meant = dialogue::parse_command(sentence).descriptions;
      dialogue::Exchange x = session.hear(synthesizer.speak(sentence, voice));
      auto log = [&](const std::string& person) {
        t.dialogue.push_back(fmt::format("person: {} (heard: {})", person, x.recognition.status == speech::RecognitionStatus::recognized
                                                                                 ? x.recognition.text
                                                                                 : speech::to_string(x.recognition.status)));
        t.dialogue.push_back("robot: " + x.turn.reply);
      };
      log(sentence);
      t.heard = x.recognition.text;
      t.teach_audio_seconds = x.recognition.audio_seconds;
      t.teach_decode_seconds = x.recognition.decode_seconds;
      // The person answers every question truthfully, and spells the word when asked.
      while (t.questions < params.max_questions) {
        std::string answer;
        bool yes = false;
        if (session.stage() == dialogue::NewWordStage::spelling) {
          t.spelled = true;
          answer = speech::spoken_letters(word);
        } else if (session.stage() == dialogue::NewWordStage::repeating) {
          t.repeated = true;
          answer = word;
        } else if (session.stage() != dialogue::NewWordStage::none || machine.state() == dialogue::State::confirming) {
          ++t.questions;
          // The person judges by what the sentence teaches: "the disc one" teaches what "a disc one" does.
          const auto proposed = session.stage() != dialogue::NewWordStage::none ? join_words(session.proposed()) : x.turn.heard.text;
          yes = dialogue::parse_command(proposed).descriptions == meant;
          answer = yes ? "yes" : "no";
        } else {
          break;
        }
        x = session.hear(synthesizer.speak(answer, voice));
        log(answer);
        if (yes && x.turn.acted) t.learned_on_try = t.questions;
      }
      // The person gives up: nothing is taught.
      if (session.stage() != dialogue::NewWordStage::none) session.cancel();
      if (machine.state() == dialogue::State::confirming) session.hear(synthesizer.speak("no", voice));
      for (const auto& l : x.learned) t.learned = l.word;
      if (t.learned.empty() && t.learned_on_try > 0 && !robot.last.empty()) t.learned = robot.last.front();
      score.words.push_back(std::move(t));
      const auto& done = score.words.back();
      say(fmt::format("{}: '{}' heard as '{}': {}", voice.name, word, done.heard,
                      done.right() ? fmt::format("learned on try {}{}{}", done.learned_on_try, done.repeated ? " (said alone)" : "",
                                                               done.spelled ? " (spelled)" : "")
                                   : done.learned.empty() ? "not learned" : "learned as '" + done.learned + "'"));
    }
    // Commands with the words, by the grammar the session now has.
    for (auto& t : score.words) {
      t.command = "touch the " + t.word + " one";
      const auto heard = session.recognize(synthesizer.speak(t.command, voice));
      t.command_heard = heard.text;
      const auto said = speech::words_of(t.command);
      t.command_words = int(said.size());
      t.command_errors = speech::word_errors(said, speech::words_of(heard.text));
    }
    say(fmt::format("{}: {} of {} on the first try, {} within three, {} at all; commands WER {:.2f} %", voice.name, score.within(1),
                    score.words.size(), score.within(3), score.learned_right(), 100.0 * score.command_wer()));
    r.voices.push_back(std::move(score));
  }
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

nlohmann::json NewWordsResult::to_json() const {
  nlohmann::json j;
  j["params"] = params.to_json();
  j["seconds"] = seconds;
  for (const auto& v : voices) {
    nlohmann::json jv;
    jv["voice"] = v.voice.name;
    jv["rate_wpm"] = v.voice.rate_wpm;
    jv["words"] = v.words.size();
    jv["first_try"] = v.within(1);
    jv["within_three"] = v.within(3);
    jv["learned_right"] = v.learned_right();
    jv["learned_wrong"] = v.learned_wrong();
    jv["command_wer"] = v.command_wer();
    jv["learned_command_wer"] = v.learned_command_wer();
    jv["teach_real_time_factor"] = v.teach_real_time_factor();
    for (const auto& w : v.words)
      jv["taught"].push_back({{"word", w.word},
                              {"heard", w.heard},
                              {"learned", w.learned},
                              {"learned_on_try", w.learned_on_try},
                              {"questions", w.questions},
                              {"repeated", w.repeated},
                              {"spelled", w.spelled},
                              {"dialogue", w.dialogue},
                              {"command_heard", w.command_heard}});
    j["voices"].push_back(std::move(jv));
  }
  return j;
}

std::string NewWordsResult::to_markdown() const {
  std::string md =
      "| voice | words | first try | within three | learned | learned wrong | said alone | spelled | commands WER | of words learned | RTF of teaching |\n"
      "|---|---|---|---|---|---|---|---|---|---|---|\n";
  auto pct = [](int k, std::size_t n) { return fmt::format("{} ({:.1f} %)", k, n ? 100.0 * k / double(n) : 0.0); };
  for (const auto& v : voices) {
    const int spelled = int(std::count_if(v.words.begin(), v.words.end(), [](const WordTeaching& w) { return w.spelled; }));
    const int alone = int(std::count_if(v.words.begin(), v.words.end(), [](const WordTeaching& w) { return w.repeated; }));
    md += fmt::format("| {}@{} | {} | {} | {} | {} | {} | {} | {} | {:.2f} % | {:.2f} % | {:.3f} |\n", v.voice.name,
                      v.voice.rate_wpm, v.words.size(), pct(v.within(1), v.words.size()), pct(v.within(3), v.words.size()),
                      pct(v.learned_right(), v.words.size()), v.learned_wrong(), alone, spelled, 100.0 * v.command_wer(),
                      100.0 * v.learned_command_wer(), v.teach_real_time_factor());
  }
  for (const auto& v : voices) {
    std::string wrong;
    for (const auto& w : v.words)
      if (!w.right() || w.learned_on_try != 1)
        wrong += fmt::format("| {} | {} | {} | {} |\n", w.word, w.heard,
                             w.right() ? fmt::format("try {}{}{}", w.learned_on_try, w.repeated ? ", said alone" : "", w.spelled ? ", spelled" : "") : "not learned",
                             w.command_heard);
    if (!wrong.empty())
      md += fmt::format("\n{}@{}: not learned on the first try\n\n| word | first heard | learned | command heard |\n|---|---|---|---|\n{}",
                        v.voice.name, v.voice.rate_wpm, wrong);
  }
  return md;
}

cv::Mat NewWordsResult::figure() const {
  const int row = 26, left = 250, width = 700, bar_width = width - left - 20;
  cv::Mat img(60 + row * int(voices.size()) + 40, width, CV_8UC3, cv::Scalar(255, 255, 255));
  cv::putText(img, "New words by voice: learned right (first try / within three / at all)", {10, 22}, cv::FONT_HERSHEY_SIMPLEX,
              0.5, {0, 0, 0}, 1, cv::LINE_AA);
  const int top = 40;
  auto x_of = [&](double fraction) { return left + int(fraction * bar_width); };
  for (std::size_t i = 0; i < voices.size(); ++i) {
    const auto& v = voices[i];
    const double n = double(std::max<std::size_t>(1, v.words.size()));
    const int y = top + row * int(i);
    cv::putText(img, v.voice.name, {10, y + 17}, cv::FONT_HERSHEY_SIMPLEX, 0.45, {0, 0, 0}, 1, cv::LINE_AA);
    cv::rectangle(img, {left, y + 3}, {x_of(v.learned_right() / n), y + row - 3}, {230, 210, 190}, cv::FILLED);
    cv::rectangle(img, {left, y + 3}, {x_of(v.within(3) / n), y + row - 3}, {200, 150, 90}, cv::FILLED);
    cv::rectangle(img, {left, y + 3}, {x_of(v.within(1) / n), y + row - 3}, {140, 80, 20}, cv::FILLED);
    cv::putText(img, fmt::format("{} / {} / {}", v.within(1), v.within(3), v.learned_right()), {x_of(0.02), y + 18},
                cv::FONT_HERSHEY_SIMPLEX, 0.42, {255, 255, 255}, 1, cv::LINE_AA);
  }
  const int bottom = top + row * int(voices.size());
  for (const double goal : {0.9, 0.98}) {
    cv::line(img, {x_of(goal), top - 4}, {x_of(goal), bottom + 4}, {0, 0, 200}, 1, cv::LINE_AA);
    cv::putText(img, fmt::format("{:.0f} %", 100 * goal), {x_of(goal) - 14, bottom + 20}, cv::FONT_HERSHEY_SIMPLEX, 0.4,
                {0, 0, 200}, 1, cv::LINE_AA);
  }
  cv::line(img, {left, bottom + 4}, {left + bar_width, bottom + 4}, {0, 0, 0}, 1);
  return img;
}

}  // namespace ris::experiments
