#include "ris/speech/denoise.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <fmt/format.h>
#include <vector>

#include "ris/core/error.h"

namespace ris::speech {

void DenoiseParams::validate() const {
  if (!(frame_seconds >= 0.008 && frame_seconds <= 0.128))
    throw InputError(fmt::format("denoise: frame_seconds = {} must be in [0.008, 0.128]", frame_seconds));
  if (!(noise_quantile > 0.0 && noise_quantile < 1.0))
    throw InputError(fmt::format("denoise: noise_quantile = {} must be in (0, 1)", noise_quantile));
  if (!(smoothing >= 0.0 && smoothing < 1.0)) throw InputError(fmt::format("denoise: smoothing = {} must be in [0, 1)", smoothing));
  if (!(gain_floor > 0.0 && gain_floor <= 1.0)) throw InputError(fmt::format("denoise: gain_floor = {} must be in (0, 1]", gain_floor));
}

namespace {

// In-place radix-2 FFT of a power-of-two length; `inverse` without the 1/n.
void fft(std::vector<std::complex<double>>& a, bool inverse) {
  const std::size_t n = a.size();
  for (std::size_t i = 1, j = 0; i < n; ++i) {
    std::size_t bit = n >> 1;
    for (; j & bit; bit >>= 1) j ^= bit;
    j ^= bit;
    if (i < j) std::swap(a[i], a[j]);
  }
  for (std::size_t len = 2; len <= n; len <<= 1) {
    const double angle = 2.0 * M_PI / double(len) * (inverse ? 1.0 : -1.0);
    const std::complex<double> step(std::cos(angle), std::sin(angle));
    for (std::size_t i = 0; i < n; i += len) {
      std::complex<double> w(1.0, 0.0);
      for (std::size_t k = 0; k < len / 2; ++k) {
        const std::complex<double> u = a[i + k], v = a[i + k + len / 2] * w;
        a[i + k] = u + v;
        a[i + k + len / 2] = u - v;
        w *= step;
      }
    }
  }
}

}  // namespace

Audio denoise(const Audio& audio, const DenoiseParams& params) {
  params.validate();
  std::size_t n = 1;
  while (double(n) < params.frame_seconds * audio.sample_rate) n <<= 1;
  const std::size_t hop = n / 2, bins = n / 2 + 1;
  if (audio.samples.size() < 2 * n) return audio;
  // Square-root Hann windows at half overlap, in analysis and synthesis, add up to one.
  std::vector<double> window(n);
  for (std::size_t i = 0; i < n; ++i) window[i] = std::sqrt(0.5 - 0.5 * std::cos(2.0 * M_PI * double(i) / double(n)));
  const std::size_t frames = (audio.samples.size() - n) / hop + 1;
  std::vector<std::vector<std::complex<double>>> spectra(frames, std::vector<std::complex<double>>(n));
  std::vector<double> power(frames * bins);
  for (std::size_t f = 0; f < frames; ++f) {
    auto& s = spectra[f];
    for (std::size_t i = 0; i < n; ++i) s[i] = window[i] * double(audio.samples[f * hop + i]);
    fft(s, false);
    for (std::size_t k = 0; k < bins; ++k) power[f * bins + k] = std::norm(s[k]);
  }
  // The noise: each frequency's power at the quantile, over the frames. The quantile of noise alone is below its
  // mean (for exponentially distributed power, by -ln(1 - q): 8 dB at q = 0.15), so the filter is a gentle one;
  // the gain floor and quantile were tuned with it so.
  std::vector<double> noise(bins), column(frames);
  const std::size_t q = std::min(frames - 1, std::size_t(params.noise_quantile * double(frames)));
  for (std::size_t k = 0; k < bins; ++k) {
    for (std::size_t f = 0; f < frames; ++f) column[f] = power[f * bins + k];
    std::nth_element(column.begin(), column.begin() + std::ptrdiff_t(q), column.end());
    noise[k] = std::max(column[q], 1e-9);
  }
  std::vector<double> out(audio.samples.size(), 0.0), last_clean(bins, 0.0);
  for (std::size_t f = 0; f < frames; ++f) {
    auto& s = spectra[f];
    for (std::size_t k = 0; k < bins; ++k) {
      const double posterior = power[f * bins + k] / noise[k];  // a posteriori SNR
      const double prior = params.smoothing * last_clean[k] / noise[k] + (1.0 - params.smoothing) * std::max(posterior - 1.0, 0.0);
      const double gain = std::max(prior / (1.0 + prior), params.gain_floor);
      last_clean[k] = gain * gain * power[f * bins + k];
      s[k] *= gain;
      if (k > 0 && k < n / 2) s[n - k] = std::conj(s[k]);
    }
    fft(s, true);
    for (std::size_t i = 0; i < n; ++i) out[f * hop + i] += window[i] * s[i].real() / double(n);
  }
  Audio result = audio;
  // The first and last half frames have one window only: they are kept as they were.
  for (std::size_t i = hop; i < (frames - 1) * hop + hop; ++i)
    result.samples[i] = std::int16_t(std::clamp(std::lround(out[i]), -32768L, 32767L));
  return result;
}

}  // namespace ris::speech
