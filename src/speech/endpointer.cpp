#include "ris/speech/endpointer.h"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>

#include "ris/core/error.h"

namespace ris::speech {

namespace {
constexpr double kFloorMinDbfs = -90.0;
}  // namespace

void EndpointParams::validate() const {
  auto in = [](double v, double lo, double hi, const char* name) {
    if (!(v >= lo && v <= hi)) throw InputError(fmt::format("endpointing: {} = {} must be in {}..{}", name, v, lo, hi));
  };
  in(frame_s, 0.005, 0.1, "frame_s");
  in(speech_above_floor_db, 1, 60, "speech_above_floor_db");
  in(min_level_dbfs, -90, 0, "min_level_dbfs");
  in(min_speech_s, 0.0, 2.0, "min_speech_s");
  in(trailing_silence_s, 0.05, 5.0, "trailing_silence_s");
  in(pre_roll_s, 0.0, 2.0, "pre_roll_s");
  in(max_utterance_s, 0.5, 60.0, "max_utterance_s");
}

Endpointer::Endpointer(int sample_rate, EndpointParams params) : rate_(sample_rate), p_(params) {
  if (sample_rate < 8000 || sample_rate > 48000)
    throw InputError(fmt::format("endpointing: sample rate {} Hz must be in 8000..48000", sample_rate));
  p_.validate();
  frame_len_ = std::max<std::size_t>(1, static_cast<std::size_t>(std::lround(p_.frame_s * rate_)));
}

std::vector<Audio> Endpointer::feed(const std::int16_t* samples, std::size_t count) {
  std::vector<Audio> done;
  pending_.insert(pending_.end(), samples, samples + count);
  std::size_t at = 0;
  for (; at + frame_len_ <= pending_.size(); at += frame_len_) frame(pending_.data() + at, done);
  pending_.erase(pending_.begin(), pending_.begin() + static_cast<std::ptrdiff_t>(at));
  return done;
}

void Endpointer::frame(const std::int16_t* f, std::vector<Audio>& done) {
  double energy = 0.0;
  for (std::size_t i = 0; i < frame_len_; ++i) energy += double(f[i]) * f[i];
  const double rms = std::sqrt(energy / double(frame_len_));
  const double db = 20.0 * std::log10(std::max(rms, 1e-3) / 32768.0);
  // The floor drops at once to a quieter frame (but not below -90 dBFS: digital silence would leave only
  // min_level_dbfs as the gate) and creeps up otherwise, 0.5 dB per second, during speech too, so that noise
  // that grows louder is followed rather than heard as one endless utterance.
  const double quiet = std::max(db, kFloorMinDbfs);
  if (!floor_set_ || quiet < floor_db_) floor_db_ = quiet, floor_set_ = true;
  else floor_db_ += 0.5 * p_.frame_s;
  const bool speech = db >= floor_db_ + p_.speech_above_floor_db && db >= p_.min_level_dbfs;
  const std::size_t pre = static_cast<std::size_t>(p_.pre_roll_s * rate_);
  const int min_speech = static_cast<int>(std::ceil(p_.min_speech_s / p_.frame_s));
  const int end_silence = static_cast<int>(std::ceil(p_.trailing_silence_s / p_.frame_s));
  const std::size_t max_len = static_cast<std::size_t>(p_.max_utterance_s * rate_);
  auto emit = [&] {
    done.push_back(Audio{rate_, std::move(current_)});
    current_.clear();
    in_utterance_ = false;
    speech_frames_ = silence_frames_ = 0;
  };
  if (!in_utterance_) {
    if (speech) {
      if (speech_frames_ == 0) current_.assign(history_.begin(), history_.end());  // pre-roll
      current_.insert(current_.end(), f, f + frame_len_);
      if (++speech_frames_ >= std::max(1, min_speech)) in_utterance_ = true, silence_frames_ = 0;
    } else {
      speech_frames_ = 0;
      current_.clear();
    }
    history_.insert(history_.end(), f, f + frame_len_);
    if (history_.size() > pre) history_.erase(history_.begin(), history_.end() - static_cast<std::ptrdiff_t>(pre));
    return;
  }
  current_.insert(current_.end(), f, f + frame_len_);
  silence_frames_ = speech ? 0 : silence_frames_ + 1;
  if (silence_frames_ >= end_silence || current_.size() >= max_len) {
    emit();
    history_.clear();
  }
}

std::optional<Audio> Endpointer::finish() {
  if (!in_utterance_) return std::nullopt;
  current_.insert(current_.end(), pending_.begin(), pending_.end());
  pending_.clear();
  Audio a{rate_, std::move(current_)};
  current_.clear();
  in_utterance_ = false;
  speech_frames_ = silence_frames_ = 0;
  return a;
}

}  // namespace ris::speech
