// Utterances out of a continuous stream (the microphone, a raw PCM stream): energy-based endpointing. A frame
// is speech when its level is above the noise floor by `speech_above_floor_db`; an utterance starts after
// `min_speech_s` of speech and ends after `trailing_silence_s` of non-speech, with `pre_roll_s` kept before
// its start. The noise floor follows the quietest frames.
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "ris/core/config.h"
#include "ris/speech/audio.h"

namespace ris::speech {

struct EndpointParams {
  double frame_s = 0.02;              ///< Analysis frame [s].
  double speech_above_floor_db = 12;  ///< A frame this far above the noise floor is speech [dB].
  double min_level_dbfs = -50;        ///< ... and at least this loud [dB full scale].
  double min_speech_s = 0.15;         ///< Speech needed to start an utterance [s].
  double trailing_silence_s = 0.5;    ///< Non-speech that ends it [s].
  double pre_roll_s = 0.2;            ///< Audio kept before the start [s].
  double max_utterance_s = 10.0;      ///< An utterance is cut here [s].
  /// Throws InputError naming a bad value.
  void validate() const;
  template <class V>
  void fields(V& v) {
    v("frame_s", frame_s)("speech_above_floor_db", speech_above_floor_db)("min_level_dbfs", min_level_dbfs)(
        "min_speech_s", min_speech_s)("trailing_silence_s", trailing_silence_s)("pre_roll_s", pre_roll_s)(
        "max_utterance_s", max_utterance_s);
  }
  nlohmann::json to_json() const { return config::to_json(*this); }
  static EndpointParams from_json(const nlohmann::json& j, const std::string& path = "endpoint") {
    return config::from_json<EndpointParams>(j, path);
  }
};

class Endpointer {
 public:
  /// Throws InputError for a rate outside 8000..48000 Hz or bad params.
  explicit Endpointer(int sample_rate, EndpointParams params = {});
  /// Feeds samples; returns the utterances that ended within them (in order).
  std::vector<Audio> feed(const std::int16_t* samples, std::size_t count);
  /// The end of the stream: the utterance in progress, if it had started.
  std::optional<Audio> finish();
  double noise_floor_dbfs() const { return floor_db_; }

 private:
  void frame(const std::int16_t* f, std::vector<Audio>& done);
  int rate_;
  EndpointParams p_;
  std::size_t frame_len_;
  std::vector<std::int16_t> pending_;   // samples not yet in a whole frame
  std::vector<std::int16_t> history_;   // the pre-roll (before an utterance)
  std::vector<std::int16_t> current_;   // the utterance being collected (or speech not yet long enough)
  bool in_utterance_ = false;
  int speech_frames_ = 0, silence_frames_ = 0;
  double floor_db_ = -90.0;
  bool floor_set_ = false;
};

}  // namespace ris::speech
