#include "ris/speech/utterances.h"

#include <algorithm>
#include <fmt/format.h>
#include <memory>

#include "ris/core/error.h"

namespace ris::speech {

SampleSource pcm_source(std::istream& in) {
  return [&in](std::size_t count, std::vector<std::int16_t>& out) {
    const std::size_t start = out.size();
    out.resize(start + count);
    in.read(reinterpret_cast<char*>(out.data() + start), static_cast<std::streamsize>(count * sizeof(std::int16_t)));
    out.resize(start + static_cast<std::size_t>(in.gcount()) / sizeof(std::int16_t));
  };
}

SampleSource microphone_source(AudioInput& mic, double seconds) {
  auto read = std::make_shared<std::size_t>(0);
  return [&mic, seconds, read](std::size_t count, std::vector<std::int16_t>& out) {
    if (seconds > 0 && static_cast<double>(*read) / mic.sample_rate() >= seconds) return;
    const std::size_t before = out.size();
    mic.read(count, out);
    *read += out.size() - before;
  };
}

std::size_t utterances(const SampleSource& source, int sample_rate,
                       const std::function<void(const Utterance&)>& on_utterance, const EndpointParams& params,
                       double chunk_s) {
  if (!(chunk_s > 0.0 && chunk_s <= 1.0)) throw InputError(fmt::format("utterances: chunk_s = {} must be in (0, 1] s", chunk_s));
  Endpointer endpointer(sample_rate, params);
  const auto chunk = static_cast<std::size_t>(std::max(1.0, sample_rate * chunk_s));
  std::vector<std::int16_t> samples;
  samples.reserve(chunk);
  std::size_t read = 0, count = 0;
  for (;;) {
    samples.clear();
    source(chunk, samples);
    if (samples.empty()) break;
    read += samples.size();
    for (auto& u : endpointer.feed(samples.data(), samples.size())) {
      ++count;
      on_utterance({std::move(u), static_cast<double>(read) / sample_rate, false});
    }
  }
  if (auto u = endpointer.finish()) {
    ++count;
    on_utterance({std::move(*u), static_cast<double>(read) / sample_rate, true});
  }
  return count;
}

}  // namespace ris::speech
