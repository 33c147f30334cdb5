// Speech: decoding a spoken Token Test command with PocketSphinx and the generated grammar (the real-time
// factor is the counter rtf: decoding time / audio duration), and synthesizing it with espeak-ng.
//
// Run: build/bench/bench_speech --benchmark_format=json
#include <benchmark/benchmark.h>

#include "ris/speech/grammar.h"
#include "ris/speech/recognizer.h"
#include "ris/speech/synthesizer.h"

namespace {

using namespace ris::speech;

const std::vector<std::string> kWords = {"red", "black", "yellow", "white", "green", "small", "large", "circle", "square", "token", "one"};

void BM_RecognizeCommand(benchmark::State& state) {
  Recognizer recognizer;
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
BENCHMARK(BM_RecognizeCommand)->Unit(benchmark::kMillisecond);

void BM_SynthesizeCommand(benchmark::State& state) {
  Synthesizer synth;
  for (auto _ : state) benchmark::DoNotOptimize(synth.speak("touch the large white circle and the small green square").samples.size());
}
BENCHMARK(BM_SynthesizeCommand)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
