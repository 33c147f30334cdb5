// Speech: decoding a spoken Token Test command with PocketSphinx and the generated grammar (the real-time
// factor is the counter rtf: decoding time / audio duration), with and without the garbage model and the speech
// enhancement; the enhancement alone; the CMU dictionary searched for a heard word; synthesizing with espeak-ng.
//
// Run: build/bench/bench_speech --benchmark_format=json
#include <benchmark/benchmark.h>

#include "ris/dialogue/voice.h"
#include "ris/speech/denoise.h"
#include "ris/speech/new_words.h"
#include "ris/speech/grammar.h"
#include "ris/speech/pronunciation.h"
#include "ris/speech/recognizer.h"
#include "ris/speech/synthesizer.h"

namespace {

using namespace ris::speech;

const std::vector<std::string> kWords = {"red", "black", "yellow", "white", "green", "small", "large", "circle", "square", "token", "one"};

// Arguments: the garbage model on (its probability 0.01) or off, the speech enhancement on or off, the cross-check
// of three front ends (two more decoders in threads) and the background-speech check (12 dB) on or off.
void BM_RecognizeCommand(benchmark::State& state) {
  RecognizerParams params;
  params.garbage_probability = state.range(0) ? 0.01 : 0.0;
  params.denoise.enabled = state.range(1) != 0;
  params.cross_check = state.range(2) != 0;
  params.background_db = state.range(2) ? 12.0 : 0.0;
  Recognizer recognizer(params);
  std::vector<std::string> all = kWords;
  all.insert(all.end(), command_words().begin(), command_words().end());
  recognizer.set_grammar(CommandGrammar{kWords, 3}.jsgf(), all);
  const Audio audio = Synthesizer().speak("touch the large white circle and the small green square");
  double decode = 0.0;
  for (auto _ : state) {
    const Recognition r = recognizer.recognize(audio);
    decode += r.decode_seconds;
    benchmark::DoNotOptimize(r.text);
  }
  state.counters["rtf"] = decode / (audio.seconds() * double(state.iterations()));
  state.counters["audio_s"] = audio.seconds();
}
BENCHMARK(BM_RecognizeCommand)
    ->ArgNames({"garbage", "denoise", "checks"})
    ->Args({0, 0, 0})
    ->Args({1, 0, 0})
    ->Args({0, 1, 0})
    ->Args({0, 0, 1})
    ->Args({1, 0, 1})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

void BM_Denoise(benchmark::State& state) {
  const Audio audio = resample(Synthesizer().speak("touch the large white circle and the small green square"), 16000);
  const DenoiseParams params{.enabled = true};
  for (auto _ : state) benchmark::DoNotOptimize(denoise(audio, params).samples.data());
  state.counters["audio_s"] = audio.seconds();
}
BENCHMARK(BM_Denoise)->Unit(benchmark::kMillisecond);

// The CMU dictionary's 20 words nearest a heard "crimson" with two phones wrong.
void BM_NearestCmuWords(benchmark::State& state) {
  const PronouncingDictionary& cmu = PronouncingDictionary::cmu();
  const std::vector<std::string> heard = split_phones("K R IH M S AH M");
  for (auto _ : state) benchmark::DoNotOptimize(cmu.nearest(heard, 20).size());
  state.counters["pronunciations"] = double(cmu.size());
}
BENCHMARK(BM_NearestCmuWords)->Unit(benchmark::kMillisecond);

// ris listen's grammar (the default vocabulary and the tokens' words), with the new-word path (the domain's words
// in the teaching sentence) off or on; a command, or a teaching of a new word.
class Nothing : public ris::dialogue::Robot {
 public:
  ris::dialogue::Outcome teach(const std::vector<std::string>&) override { return {}; }
  ris::dialogue::Outcome touch(const std::vector<std::vector<std::string>>&) override { return {}; }
  ris::dialogue::Outcome imagine(const std::vector<std::string>&) override { return {}; }
};

void BM_RecognizeListenGrammar(benchmark::State& state) {
  Nothing robot;
  ris::dialogue::StateMachine machine(robot);
  ris::dialogue::VoiceParams params;
  params.new_words.enabled = state.range(0) != 0;
  ris::dialogue::VoiceSession session(machine, [] { return kWords; }, params);
  const Audio audio = Synthesizer().speak(state.range(1) ? "this is a crimson one" : "touch the large white circle and the small green square");
  double decode = 0.0;
  for (auto _ : state) {
    const Recognition r = session.recognize(audio);
    decode += r.decode_seconds;
    benchmark::DoNotOptimize(r.text);
  }
  state.counters["rtf"] = decode / (audio.seconds() * double(state.iterations()));
  state.counters["audio_s"] = audio.seconds();
  state.counters["new_words"] = double(session.new_words().size());
}
BENCHMARK(BM_RecognizeListenGrammar)
    ->ArgNames({"new_words", "teaching"})
    ->Args({0, 0})
    ->Args({1, 0})
    ->Args({1, 1})
    ->Unit(benchmark::kMillisecond);

// A heard spelling matched to the CMU dictionary's 134k words.
void BM_NearestSpelling(benchmark::State& state) {
  const auto& words = PronouncingDictionary::cmu().words();
  for (auto _ : state) benchmark::DoNotOptimize(nearest_spelling("creimsen", words).word);
  state.counters["words"] = double(words.size());
}
BENCHMARK(BM_NearestSpelling)->Unit(benchmark::kMillisecond);

void BM_SynthesizeCommand(benchmark::State& state) {
  Synthesizer synth;
  for (auto _ : state) benchmark::DoNotOptimize(synth.speak("touch the large white circle and the small green square").samples.size());
}
BENCHMARK(BM_SynthesizeCommand)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
