// Signals for the speech tests.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>

#include "ris/speech/audio.h"

namespace ris::speech {

inline Audio tone(double hz, int rate, double seconds, double amplitude = 8000) {
  Audio a;
  a.sample_rate = rate;
  for (int k = 0; k < int(seconds * rate); ++k)
    a.samples.push_back(std::int16_t(std::clamp(amplitude * std::sin(2 * M_PI * hz * k / rate), -32768.0, 32767.0)));
  return a;
}

inline int zero_crossings(const Audio& a) {
  int n = 0;
  for (std::size_t k = 1; k < a.samples.size(); ++k) n += (a.samples[k - 1] < 0) != (a.samples[k] < 0);
  return n;
}

// `clean` with white noise (seeded) `snr_db` below it, over the whole utterance.
inline Audio with_white_noise(const Audio& clean, double snr_db, unsigned seed) {
  double p = 0.0;
  for (const auto s : clean.samples) p += double(s) * s;
  p /= double(clean.samples.size());
  std::mt19937 rng(seed);
  std::normal_distribution<double> g(0.0, std::sqrt(p / std::pow(10.0, snr_db / 10.0)));
  Audio noisy = clean;
  for (auto& s : noisy.samples) s = std::int16_t(std::clamp(double(s) + g(rng), -32768.0, 32767.0));
  return noisy;
}

}  // namespace ris::speech
