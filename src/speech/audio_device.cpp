#include "ris/speech/audio_device.h"

#include <alsa/asoundlib.h>
#include <fmt/format.h>

#include "ris/core/error.h"

namespace ris::speech {

namespace {

// ALSA prints its own lines to stderr on a failed open; the InputError says it once, clearly.
void quiet_alsa(const char*, int, const char*, int, const char*, ...) {}

snd_pcm_t* open_pcm(const std::string& device, snd_pcm_stream_t stream, int rate) {
  snd_lib_error_set_handler(quiet_alsa);
  snd_pcm_t* pcm = nullptr;
  const char* what = stream == SND_PCM_STREAM_PLAYBACK ? "playback" : "capture";
  if (const int e = snd_pcm_open(&pcm, device.c_str(), stream, 0); e < 0)
    throw EnvironmentError(fmt::format("sound card '{}' cannot be opened for {}: {}", device, what, snd_strerror(e)));
  // 16-bit mono, ALSA resampling allowed, 100 ms of latency.
  if (const int e = snd_pcm_set_params(pcm, SND_PCM_FORMAT_S16_LE, SND_PCM_ACCESS_RW_INTERLEAVED, 1,
                                       static_cast<unsigned>(rate), 1, 100000);
      e < 0) {
    snd_pcm_close(pcm);
    throw EnvironmentError(fmt::format("sound card '{}' refuses 16-bit mono {} at {} Hz: {}", device, what, rate, snd_strerror(e)));
  }
  return pcm;
}

}  // namespace

struct AudioOutput::Impl {
  std::string device;
  snd_pcm_t* pcm = nullptr;
  int rate = 0;
  ~Impl() {
    if (pcm) snd_pcm_close(pcm);
  }
};

AudioOutput::AudioOutput(const std::string& device) : impl_(std::make_unique<Impl>()) {
  impl_->device = device;
  // Opened now so a missing card is reported at once; reopened when a clip has another rate.
  impl_->pcm = open_pcm(device, SND_PCM_STREAM_PLAYBACK, 22050);
  impl_->rate = 22050;
}

AudioOutput::~AudioOutput() = default;

void AudioOutput::play(const Audio& audio) {
  if (audio.samples.empty()) return;
  if (audio.sample_rate != impl_->rate || !impl_->pcm) {
    if (impl_->pcm) snd_pcm_close(impl_->pcm);
    impl_->pcm = nullptr;
    impl_->rate = 0;  // reopened on the next play if this open fails
    impl_->pcm = open_pcm(impl_->device, SND_PCM_STREAM_PLAYBACK, audio.sample_rate);
    impl_->rate = audio.sample_rate;
  }
  const std::int16_t* p = audio.samples.data();
  snd_pcm_uframes_t left = audio.samples.size();
  while (left > 0) {
    snd_pcm_sframes_t n = snd_pcm_writei(impl_->pcm, p, left);
    if (n < 0) n = snd_pcm_recover(impl_->pcm, static_cast<int>(n), 1);
    if (n < 0) throw EnvironmentError(fmt::format("sound card '{}': playback failed: {}", impl_->device, snd_strerror(int(n))));
    p += n;
    left -= static_cast<snd_pcm_uframes_t>(n);
  }
  snd_pcm_drain(impl_->pcm);
  snd_pcm_prepare(impl_->pcm);
}

struct AudioInput::Impl {
  std::string device;
  snd_pcm_t* pcm = nullptr;
  ~Impl() {
    if (pcm) snd_pcm_close(pcm);
  }
};

AudioInput::AudioInput(const std::string& device, int sample_rate) : impl_(std::make_unique<Impl>()), rate_(sample_rate) {
  if (sample_rate < 8000 || sample_rate > 48000)
    throw InputError(fmt::format("microphone: sample rate {} Hz must be in 8000..48000", sample_rate));
  impl_->device = device;
  impl_->pcm = open_pcm(device, SND_PCM_STREAM_CAPTURE, sample_rate);
}

AudioInput::~AudioInput() = default;

void AudioInput::read(std::size_t samples, std::vector<std::int16_t>& out) {
  const std::size_t start = out.size();
  out.resize(start + samples);
  std::size_t got = 0;
  while (got < samples) {
    const snd_pcm_sframes_t n = snd_pcm_readi(impl_->pcm, out.data() + start + got, samples - got);
    if (n < 0) {
      // An overrun (the program was busy, e.g. while the arm moved): recovered, the samples lost, reading goes on.
      if (const int e = snd_pcm_recover(impl_->pcm, static_cast<int>(n), 1); e < 0)
        throw EnvironmentError(fmt::format("microphone '{}': capture failed: {}", impl_->device, snd_strerror(e)));
      ++overruns_;
      continue;
    }
    got += static_cast<std::size_t>(n);
  }
  out.resize(start + got);
}

}  // namespace ris::speech
