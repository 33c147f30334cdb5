// Speech enhancement: noise comes down, clean speech stays, bad parameters are named.
#include "ris/speech/denoise.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "ris/core/error.h"
#include "ris/speech/synthesizer.h"
#include "signals.h"
#include "support/test_util.h"

namespace ris::speech {
namespace {

// The power of `a - b` over the power of `b` [dB].
double error_db(const Audio& a, const Audio& b) {
  double e = 0.0, p = 0.0;
  for (std::size_t i = 0; i < b.samples.size(); ++i) {
    const double d = double(a.samples[i]) - double(b.samples[i]);
    e += d * d;
    p += double(b.samples[i]) * double(b.samples[i]);
  }
  return 10.0 * std::log10(e / p);
}

TEST(Denoise, WhiteNoiseComesDownAroundSpeech) {
  const Audio clean = resample(Synthesizer().speak("touch the large white square and the small green circle"), 16000);
  const Audio noisy = with_white_noise(clean, 10.0, 3);
  DenoiseParams p;
  p.enabled = true;
  const Audio out = denoise(noisy, p);
  ASSERT_EQ(out.samples.size(), noisy.samples.size());
  EXPECT_EQ(out.sample_rate, 16000);
  const double before = error_db(noisy, clean), after = error_db(out, clean);
  std::cout << "error against the clean speech: " << before << " dB before, " << after << " dB after\n";
  EXPECT_LT(after, before - 2.0);  // 3.3 dB measured; the gain floor bounds it near 10 dB
}

TEST(Denoise, CleanSpeechIsKept) {
  const Audio clean = resample(Synthesizer().speak("this is a small red circle"), 16000);
  const Audio out = denoise(clean, DenoiseParams{.enabled = true});
  EXPECT_LT(error_db(out, clean), -10.0);  // a tenth of the power changed, at most
}

TEST(Denoise, ShortAudioIsReturnedAndBadParametersAreNamed) {
  const Audio blip = tone(440.0, 16000, 0.03);
  EXPECT_EQ(denoise(blip, {}).samples, blip.samples);
  RIS_EXPECT_THROW_MSG(denoise(blip, DenoiseParams{.noise_quantile = 1.5}), InputError, "noise_quantile", "1.5");
  RIS_EXPECT_THROW_MSG(denoise(blip, DenoiseParams{.gain_floor = 0.0}), InputError, "gain_floor");
  RIS_EXPECT_THROW_MSG(denoise(blip, DenoiseParams{.frame_seconds = 1.0}), InputError, "frame_seconds");
}

}  // namespace
}  // namespace ris::speech
