// The sound card, through ALSA: the robot's replies played, the microphone recorded. A machine without one
// (a server, this project's CI) gets an InputError naming the device and ALSA's reason.
#pragma once

#include <memory>
#include <string>

#include "ris/speech/audio.h"

namespace ris::speech {

class AudioOutput {
 public:
  /// Opens `device` for playback ("default": the system's). Throws InputError when it cannot.
  explicit AudioOutput(const std::string& device = "default");
  ~AudioOutput();
  AudioOutput(const AudioOutput&) = delete;
  AudioOutput& operator=(const AudioOutput&) = delete;
  /// Plays `audio` to the end (blocking). Throws InputError on a device error.
  void play(const Audio& audio);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

class AudioInput {
 public:
  /// Opens `device` for capture, 16-bit mono at `sample_rate` [Hz]. Throws InputError when it cannot.
  explicit AudioInput(const std::string& device = "default", int sample_rate = 16000);
  ~AudioInput();
  AudioInput(const AudioInput&) = delete;
  AudioInput& operator=(const AudioInput&) = delete;
  /// Blocks until `samples` samples are read; appends them to `out`. An overrun (audio lost while the program
  /// was busy) is recovered and counted. Throws InputError when the device fails.
  void read(std::size_t samples, std::vector<std::int16_t>& out);
  int sample_rate() const { return rate_; }
  int overruns() const { return overruns_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  int rate_ = 16000;
  int overruns_ = 0;
};

}  // namespace ris::speech
