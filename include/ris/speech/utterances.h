// A continuous stream (the microphone, raw PCM from a file or a pipe) cut into utterances as they end, for a
// session that answers while the person goes on talking (ris listen --raw, --mic).
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <istream>
#include <vector>

#include "ris/speech/audio.h"
#include "ris/speech/audio_device.h"
#include "ris/speech/endpointer.h"

namespace ris::speech {

/// Appends up to `count` samples (16-bit mono) to `out`; appending none ends the stream.
using SampleSource = std::function<void(std::size_t count, std::vector<std::int16_t>& out)>;

/// Raw 16-bit little-endian mono PCM from `in` (an odd trailing byte is dropped).
SampleSource pcm_source(std::istream& in);
/// The microphone, until `seconds` of audio were read (0: until the program ends). Throws EnvironmentError
/// when the device fails.
SampleSource microphone_source(AudioInput& mic, double seconds);

struct Utterance {
  Audio audio;
  double end_s = 0.0;   ///< How far into the stream it was found [s] (the end of the chunk that ended it).
  bool at_end = false;  ///< Cut by the end of the stream rather than by silence.
};

/// Reads `source` in chunks of `chunk_s` seconds at `sample_rate` [Hz], cuts it into utterances by energy
/// (Endpointer with `params`), and calls `on_utterance` for each as soon as it ends. Returns how many there were.
/// Throws InputError for a bad rate or parameters.
std::size_t utterances(const SampleSource& source, int sample_rate,
                       const std::function<void(const Utterance&)>& on_utterance, const EndpointParams& params = {},
                       double chunk_s = 0.1);

}  // namespace ris::speech
