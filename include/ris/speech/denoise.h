// Speech enhancement before recognition (issue 17): a Wiener filter in the short-time spectrum, its a priori SNR
// by the decision-directed rule (Ephraim and Malah 1984), the noise spectrum as a low quantile of each
// frequency's power over the utterance (quantile-based noise estimation, Stahl, Fischer and Bippus 2000), which
// holds while the person pauses between words. PocketSphinx's own noise removal works on its mel bands after this.
#pragma once

#include "ris/core/config.h"
#include "ris/speech/audio.h"

namespace ris::speech {

struct DenoiseParams {
  bool enabled = false;
  double frame_seconds = 0.032;   ///< Analysis frame [s] (512 samples at 16 kHz; rounded to a power of two).
  double noise_quantile = 0.15;   ///< The noise power of a frequency: this quantile of its power over the frames.
  double smoothing = 0.98;        ///< The decision-directed rule's weight of the last frame's clean estimate.
  double gain_floor = 0.3;        ///< The filter's lowest gain (less "musical noise" than zero; clean speech kept).
  /// Throws InputError naming the bad value.
  void validate() const;

  template <class V>
  void fields(V& v) {
    v("enabled", enabled)("frame_seconds", frame_seconds)("noise_quantile", noise_quantile)("smoothing", smoothing)(
        "gain_floor", gain_floor);
  }
};

/// `audio` filtered (same rate and length); audio shorter than two frames comes back as it is.
Audio denoise(const Audio& audio, const DenoiseParams& params);

}  // namespace ris::speech
