// Signals for the speech tests.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>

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

}  // namespace ris::speech
