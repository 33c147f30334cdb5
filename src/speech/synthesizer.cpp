#include "ris/speech/synthesizer.h"

#include <espeak-ng/speak_lib.h>

#include <fmt/format.h>
#include <mutex>
#include <stdexcept>

#include "ris/core/error.h"

namespace ris::speech {

namespace {
std::mutex& espeak_mutex() {
  static std::mutex m;
  return m;
}
std::vector<std::int16_t>* sink = nullptr;  // guarded by espeak_mutex
int collect(short* wav, int n, espeak_EVENT*) {
  if (wav && sink) sink->insert(sink->end(), wav, wav + n);
  return 0;
}
int espeak_rate() {
  static const int rate = [] {
    const int r = espeak_Initialize(AUDIO_OUTPUT_SYNCHRONOUS, 500, nullptr, 0);
    if (r <= 0) throw EnvironmentError("espeak-ng could not start (install espeak-ng and its data)");
    espeak_SetSynthCallback(collect);
    return r;
  }();
  return rate;
}
}  // namespace

void Voice::validate() const {
  if (name.empty()) throw InputError("voice: no name");
  if (rate_wpm < 80 || rate_wpm > 450) throw InputError(fmt::format("voice: rate {} wpm must be in 80..450", rate_wpm));
  if (pitch < 0 || pitch > 100) throw InputError(fmt::format("voice: pitch {} must be in 0..100", pitch));
}

std::vector<Voice> evaluation_voices() {
  // Two espeak-ng voice variants at two rates. Measured on the Token Test commands with PocketSphinx's en-us
  // model: these two reach 0–0.7 % WER; espeak-ng's plain en-us voice gets 3.6 % (175 wpm) to 9.3 % (140 wpm),
  // the British voices 8–38 %.
  return {{"en-us+f2", 150, 50}, {"en-us+f2", 175, 50}, {"en-us+m6", 150, 50}, {"en-us+m6", 175, 50}};
}

Synthesizer::Synthesizer() {
  std::lock_guard<std::mutex> lock(espeak_mutex());
  espeak_rate();
}

Audio Synthesizer::speak(const std::string& text, const Voice& voice) const {
  voice.validate();
  if (text.find_first_not_of(" \t\n") == std::string::npos) throw InputError("speak: nothing to say");
  std::lock_guard<std::mutex> lock(espeak_mutex());
  Audio a;
  a.sample_rate = espeak_rate();
  if (espeak_SetVoiceByName(voice.name.c_str()) != EE_OK)
    throw InputError(fmt::format("speak: espeak-ng has no voice '{}'", voice.name));
  espeak_SetParameter(espeakRATE, voice.rate_wpm, 0);
  espeak_SetParameter(espeakPITCH, voice.pitch, 0);
  sink = &a.samples;
  const espeak_ERROR e = espeak_Synth(text.c_str(), text.size() + 1, 0, POS_CHARACTER, 0, espeakCHARS_UTF8, nullptr, nullptr);
  espeak_Synchronize();
  sink = nullptr;
  if (e != EE_OK) throw EnvironmentError(fmt::format("espeak-ng failed to speak (error {})", int(e)));
  return a;
}

}  // namespace ris::speech
