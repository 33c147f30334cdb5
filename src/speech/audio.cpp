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
      const std::uint32_t stored_rate = u32(body + 4);
      if (stored_rate == 0 || stored_rate > kMaxSampleRate)
        throw bad(fmt::format("a sample rate of {} Hz; 1 to {} Hz expected", stored_rate, kMaxSampleRate));
      rate = int(stored_rate);
      bits = u16(body + 14);
      // WAVE_FORMAT_EXTENSIBLE: the sub-format GUID begins with the format code.
      if (format == 0xFFFE && size >= 40) format = u16(body + 24);
    } else if (std::memcmp(data.data() + pos, "data", 4) == 0) {
      pcm = body;
      pcm_bytes = size;
    }
    pos += 8 + size + (size & 1);
  }
  if (!channels) throw bad("no format chunk");
  constexpr int kPcm = 1, kFloat = 3;
  if (format != kPcm && format != kFloat) {
    const char* name = format == 2      ? "Microsoft ADPCM"
                       : format == 6    ? "A-law"
                       : format == 7    ? "mu-law"
                       : format == 0x11 ? "IMA ADPCM"
                       : format == 0x55 ? "MP3"
                       : format == 0xFFFE ? "extensible, without its sub-format"
                                          : "unknown";
    throw bad(fmt::format("format {} ({}) is not supported: integer PCM (8, 16, 24 or 32 bits) and IEEE float (32 or "
                          "64 bits) are",
                          format, name));
  }
  if (channels < 1 || channels > 2) throw bad(fmt::format("{} channels; mono or stereo expected", channels));
  const bool integer = format == kPcm;
  if (integer ? (bits != 8 && bits != 16 && bits != 24 && bits != 32) : (bits != 32 && bits != 64))
    throw bad(fmt::format("{}-bit {} samples; {} expected", bits, integer ? "PCM" : "float",
                          integer ? "8, 16, 24 or 32" : "32 or 64"));
  if (!pcm) throw bad("no data chunk");
  Audio a;
  a.sample_rate = rate;
  const std::size_t bytes = std::size_t(bits / 8), frame = std::size_t(channels) * bytes, frames = pcm_bytes / frame;
  // One sample as 16-bit: 8 and 16 bits exactly as stored, wider and float ones rounded and clamped.
  // Clamped before rounding, which would overflow for a float sample far out of [-1, 1]; NaN is silence.
  const auto to16 = [](double x) {
    return std::isnan(x) ? 0 : int(std::lround(std::clamp(x * 32768.0, -32768.0, 32767.0)));
  };
  const auto sample = [&](const unsigned char* s) -> int {
    if (integer && bits == 8) return (int(s[0]) - 128) * 256;
    if (integer && bits == 16) return int(std::int16_t(u16(s)));
    if (integer && bits == 24) {
      const std::int32_t v = std::int32_t(std::uint32_t(s[0]) << 8 | std::uint32_t(s[1]) << 16 | std::uint32_t(s[2]) << 24);
      return to16(double(v >> 8) / 8388608.0);
    }
    if (integer) return to16(double(std::int32_t(u32(s))) / 2147483648.0);
    if (bits == 32) {
      float f = 0.0f;
      std::memcpy(&f, s, 4);
      return std::isfinite(f) ? to16(f) : 0;
    }
    double d = 0.0;
    std::memcpy(&d, s, 8);
    return std::isfinite(d) ? to16(d) : 0;
  };
  a.samples.resize(frames);
  for (std::size_t f = 0; f < frames; ++f) {
    int sum = 0;
    for (int c = 0; c < channels; ++c) sum += sample(pcm + f * frame + std::size_t(c) * bytes);
    a.samples[f] = std::int16_t(sum / channels);
  }
  return a;
}

void write_wav(const std::filesystem::path& path, const Audio& a) {
  std::ofstream o(path, std::ios::binary);
  if (!o) throw InputError(fmt::format("audio '{}' cannot be written", path.string()));
  if (a.sample_rate <= 0 || a.sample_rate > int(kMaxSampleRate))
    throw InputError(fmt::format("cannot write '{}': a sample rate of {} Hz; 1 to {} Hz expected", path.string(),
                                 a.sample_rate, kMaxSampleRate));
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
