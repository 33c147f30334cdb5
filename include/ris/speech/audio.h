// Audio for speech: 16-bit PCM samples with their rate, WAV files in and out, resampling, and the checks that
// reject audio a recognizer cannot use (silence, clipping, a rate it cannot take, lengths out of range).
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "ris/core/config.h"

namespace ris::speech {

/// The highest sample rate a WAV file may declare [Hz]: beyond, it is damage (and rate × 2 bytes would overflow).
inline constexpr std::uint32_t kMaxSampleRate = 1'000'000;

struct Audio {
  int sample_rate = 16000;             ///< [Hz]
  std::vector<std::int16_t> samples;   ///< Mono.
  double seconds() const { return sample_rate > 0 ? double(samples.size()) / sample_rate : 0.0; }
};

/// Reads a WAV file: integer PCM of 8, 16, 24 or 32 bits or IEEE float of 32 or 64 bits (also as
/// WAVE_FORMAT_EXTENSIBLE), mono or stereo (mixed down), as 16-bit samples (wider ones rounded, clamped to full
/// scale). Throws InputError naming the file when it is missing, not a WAV, truncated, or of another format
/// (named: ADPCM, A-law, mu-law, MP3, ...).
Audio read_wav(const std::filesystem::path& path);
/// Writes 16-bit mono PCM. Throws InputError naming the file on failure.
void write_wav(const std::filesystem::path& path, const Audio& audio);

/// `audio` at `rate` Hz: a windowed-sinc low-pass below both Nyquist frequencies, then interpolation.
Audio resample(const Audio& audio, int rate);

enum class AudioStatus { ok, silence, clipped, wrong_rate, too_short, too_long };
std::string to_string(AudioStatus s);

struct AudioCheckParams {
  double min_rms = 100.0;           ///< Below this RMS (of 32767) the audio is silence.
  double max_clipped_fraction = 0.01;  ///< More samples at full scale than this fraction: clipped.
  int min_rate = 8000, max_rate = 48000;  ///< Rates that can be resampled to the recognizer's [Hz].
  double min_seconds = 0.2, max_seconds = 30.0;

  template <class V>
  void fields(V& v) {
    v("min_rms", min_rms)("max_clipped_fraction", max_clipped_fraction)("min_rate", min_rate)("max_rate", max_rate)(
        "min_seconds", min_seconds)("max_seconds", max_seconds);
  }
  nlohmann::json to_json() const { return config::to_json(*this); }
  static AudioCheckParams from_json(const nlohmann::json& j, const std::string& path = "audio_check") {
    return config::from_json<AudioCheckParams>(j, path);
  }
};

struct AudioCheck {
  AudioStatus status = AudioStatus::ok;
  std::string message;  ///< Why, when not ok.
  double rms = 0.0;
  double clipped_fraction = 0.0;
};

AudioCheck check_audio(const Audio& audio, const AudioCheckParams& params = {});

}  // namespace ris::speech
