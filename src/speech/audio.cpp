#include "ris/speech/audio.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fmt/format.h>
#include <fstream>

#include "ris/core/error.h"

namespace ris::speech {

namespace {
std::uint32_t u32(const unsigned char* p) { return p[0] | (p[1] << 8) | (p[2] << 16) | (std::uint32_t(p[3]) << 24); }
std::uint16_t u16(const unsigned char* p) { return std::uint16_t(p[0] | (p[1] << 8)); }
void put32(std::ofstream& o, std::uint32_t v) {
  using u8 = unsigned char;
  const u8 b[4] = {u8(v), u8(v >> 8), u8(v >> 16), u8(v >> 24)};
  o.write(reinterpret_cast<const char*>(b), 4);
}
void put16(std::ofstream& o, std::uint16_t v) {
  using u8 = unsigned char;
  const u8 b[2] = {u8(v), u8(v >> 8)};
  o.write(reinterpret_cast<const char*>(b), 2);
}
}  // namespace

Audio read_wav(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(fmt::format("audio '{}' cannot be read", path.string()));
  std::vector<unsigned char> data((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  auto bad = [&](const std::string& why) { return InputError(fmt::format("audio '{}': {}", path.string(), why)); };
  if (data.size() < 12 || std::memcmp(data.data(), "RIFF", 4) != 0 || std::memcmp(data.data() + 8, "WAVE", 4) != 0)
    throw bad("not a WAV file (no RIFF/WAVE header)");
  int channels = 0, bits = 0, rate = 0, format = 0;
  const unsigned char* pcm = nullptr;
  std::size_t pcm_bytes = 0;
  for (std::size_t pos = 12; pos + 8 <= data.size();) {
    const std::uint32_t size = u32(data.data() + pos + 4);
    const unsigned char* body = data.data() + pos + 8;
    if (pos + 8 + size > data.size()) {
      if (std::memcmp(data.data() + pos, "data", 4) == 0) throw bad("truncated: the data chunk runs past the end of the file");
      break;
    }
    if (std::memcmp(data.data() + pos, "fmt ", 4) == 0 && size >= 16) {
      format = u16(body);
      channels = u16(body + 2);
      rate = int(u32(body + 4));
      bits = u16(body + 14);
    } else if (std::memcmp(data.data() + pos, "data", 4) == 0) {
      pcm = body;
      pcm_bytes = size;
    }
    pos += 8 + size + (size & 1);
  }
  if (!channels) throw bad("no format chunk");
  if (format != 1) throw bad(fmt::format("format {} is not PCM (compressed audio is not supported)", format));
  if (channels < 1 || channels > 2) throw bad(fmt::format("{} channels; mono or stereo expected", channels));
  if (bits != 8 && bits != 16) throw bad(fmt::format("{}-bit samples; 8 or 16 expected", bits));
  if (!pcm) throw bad("no data chunk");
  Audio a;
  a.sample_rate = rate;
  const std::size_t frame = std::size_t(channels) * std::size_t(bits / 8), frames = pcm_bytes / frame;
  a.samples.resize(frames);
  for (std::size_t f = 0; f < frames; ++f) {
    int sum = 0;
    for (int c = 0; c < channels; ++c) {
      const unsigned char* s = pcm + f * frame + std::size_t(c) * std::size_t(bits / 8);
      sum += bits == 16 ? int(std::int16_t(u16(s))) : (int(s[0]) - 128) * 256;
    }
    a.samples[f] = std::int16_t(sum / channels);
  }
  return a;
}

void write_wav(const std::filesystem::path& path, const Audio& a) {
  std::ofstream o(path, std::ios::binary);
  if (!o) throw InputError(fmt::format("audio '{}' cannot be written", path.string()));
  const std::uint32_t bytes = std::uint32_t(a.samples.size() * 2);
  o.write("RIFF", 4);
  put32(o, 36 + bytes);
  o.write("WAVEfmt ", 8);
  put32(o, 16);
  put16(o, 1);
  put16(o, 1);
  put32(o, std::uint32_t(a.sample_rate));
  put32(o, std::uint32_t(a.sample_rate * 2));
  put16(o, 2);
  put16(o, 16);
  o.write("data", 4);
  put32(o, bytes);
  for (const std::int16_t s : a.samples) put16(o, std::uint16_t(s));
  o.close();
  if (!o) throw InputError(fmt::format("audio '{}' cannot be written", path.string()));
}

Audio resample(const Audio& in, int rate) {
  if (rate <= 0 || in.sample_rate <= 0) throw InputError(fmt::format("resample: rates {} -> {} Hz must be positive", in.sample_rate, rate));
  if (rate == in.sample_rate) return in;
  Audio out;
  out.sample_rate = rate;
  const double ratio = double(in.sample_rate) / rate;       // input samples per output sample
  const double cutoff = std::min(1.0, 1.0 / ratio) * 0.95;  // of the input Nyquist
  constexpr int kHalf = 16;                                 // taps each side
  const std::size_t n = std::size_t(std::floor(double(in.samples.size()) / ratio));
  out.samples.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double centre = double(i) * ratio;
    const long first = long(std::floor(centre)) - kHalf, last = long(std::floor(centre)) + kHalf;
    double acc = 0.0, norm = 0.0;
    for (long k = first; k <= last; ++k) {
      if (k < 0 || k >= long(in.samples.size())) continue;
      const double x = double(k) - centre;
      const double sinc = std::abs(x) < 1e-9 ? 1.0 : std::sin(M_PI * cutoff * x) / (M_PI * cutoff * x);
      const double window = 0.5 + 0.5 * std::cos(M_PI * x / (kHalf + 1));  // Hann
      const double w = sinc * window;
      acc += w * in.samples[std::size_t(k)];
      norm += w;
    }
    out.samples[i] = std::int16_t(std::clamp(std::lround(norm != 0 ? acc / norm : 0.0), -32768L, 32767L));
  }
  return out;
}

std::string to_string(AudioStatus s) {
  switch (s) {
    case AudioStatus::ok: return "ok";
    case AudioStatus::silence: return "silence";
    case AudioStatus::clipped: return "clipped";
    case AudioStatus::wrong_rate: return "wrong_rate";
    case AudioStatus::too_short: return "too_short";
    case AudioStatus::too_long: return "too_long";
  }
  return "?";
}

AudioCheck check_audio(const Audio& a, const AudioCheckParams& p) {
  AudioCheck c;
  if (a.sample_rate < p.min_rate || a.sample_rate > p.max_rate) {
    c.status = AudioStatus::wrong_rate;
    c.message = fmt::format("the audio is sampled at {} Hz; {}..{} Hz can be used", a.sample_rate, p.min_rate, p.max_rate);
    return c;
  }
  if (a.seconds() < p.min_seconds || a.seconds() > p.max_seconds) {
    c.status = a.seconds() < p.min_seconds ? AudioStatus::too_short : AudioStatus::too_long;
    c.message = fmt::format("the audio lasts {:.2f} s; {}..{} s can be used", a.seconds(), p.min_seconds, p.max_seconds);
    return c;
  }
  double sq = 0.0;
  std::size_t full = 0;
  for (const std::int16_t s : a.samples) {
    sq += double(s) * s;
    full += s >= 32767 || s <= -32768;
  }
  c.rms = std::sqrt(sq / double(a.samples.size()));
  c.clipped_fraction = double(full) / double(a.samples.size());
  if (c.clipped_fraction > p.max_clipped_fraction) {
    c.status = AudioStatus::clipped;
    c.message = fmt::format("{:.1f} % of the samples are at full scale: the audio is clipped", 100 * c.clipped_fraction);
  } else if (c.rms < p.min_rms) {
    c.status = AudioStatus::silence;
    c.message = fmt::format("the audio is silent (RMS {:.0f} of 32767)", c.rms);
  }
  return c;
}

}  // namespace ris::speech
