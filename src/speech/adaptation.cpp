#include "ris/speech/adaptation.h"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <optional>
#include <cstring>
#include <fstream>
#include <random>
#include <set>
#include <sstream>

#include <fmt/format.h>

#include "ris/core/error.h"
#include "ris/core/process.h"
#include "ris/core/text.h"
#include "ris/speech/grammar.h"
#include "ris/speech/new_words.h"
#include "ris/speech/pronunciation.h"

namespace ris::speech {

namespace fs = std::filesystem;

void AdaptationParams::validate() const {
  if (method != "map" && method != "mllr")
    throw InputError(fmt::format("adaptation: method '{}' must be map or mllr", method));
  if (!(min_aligned_fraction >= 0.0 && min_aligned_fraction <= 1.0))
    throw InputError(fmt::format("adaptation: min_aligned_fraction = {} must be in [0, 1]", min_aligned_fraction));
  if (base_model.empty()) throw InputError("adaptation: base_model is empty");
  if (!(pad_s >= 0.0 && pad_s <= 2.0)) throw InputError(fmt::format("adaptation: pad_s = {} must be in [0, 2] s", pad_s));
  if (!(beam > 0.0 && beam < 1.0)) throw InputError(fmt::format("adaptation: beam = {:g} must be in (0, 1)", beam));
}

nlohmann::json AdaptationResult::to_json() const {
  return {{"model_dir", model_dir.string()}, {"method", method},         {"utterances", utterances},
          {"aligned", aligned},              {"unaligned", unaligned},   {"audio_seconds", audio_seconds},
          {"seconds", seconds}};
}

std::vector<Transcribed> read_transcription(const fs::path& file) {
  std::ifstream in(file);
  if (!in) throw InputError(fmt::format("transcription: cannot read '{}'", file.string()));
  std::vector<Transcribed> out;
  int number = 0;
  for (std::string line; std::getline(in, line);) {
    ++number;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    const auto open = line.rfind('('), close = line.rfind(')');
    if (open == std::string::npos || close == std::string::npos || close < open)
      throw InputError(fmt::format("transcription: {}:{}: '{}' is not 'words (id)'", file.string(), number, line));
    std::string said = line.substr(0, open);
    for (const std::string mark : {"</s>", "<s>"})
      for (auto at = said.find(mark); at != std::string::npos; at = said.find(mark)) said.replace(at, mark.size(), " ");
    out.push_back({line.substr(open + 1, close - open - 1), join_words(words_of(said))});
  }
  if (out.empty()) throw InputError(fmt::format("transcription: '{}' lists no recording", file.string()));
  return out;
}

fs::path model_mllr(const fs::path& model_dir) {
  const fs::path m = model_dir / "mllr_matrix";
  return fs::is_regular_file(m) ? m : fs::path{};
}

namespace {

// A folder removed when it goes out of scope (the work and a failed staging folder).
struct ScratchDir {
  fs::path path;
  explicit ScratchDir(fs::path p) : path(std::move(p)) {
    std::error_code ec;
    fs::remove_all(path, ec);
    fs::create_directories(path);
  }
  ~ScratchDir() {
    std::error_code ec;
    if (!path.empty()) fs::remove_all(path, ec);
  }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;
};

std::string read_text(const fs::path& path) {
  std::ifstream f(path);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

// Runs a program of the adaptation; its log names what went wrong. A program that cannot start is an error; one
// that fails is too, unless `may_fail`, when its status is returned.
int run_tool(const std::vector<std::string>& argv, const fs::path& log, const std::string& package, bool may_fail = false) {
  const int rc = run_logged(argv, log.string());
  if (rc == -1)
    throw EnvironmentError(fmt::format("adaptation: cannot run '{}' (install {})", argv[0], package));
  if (rc != 0 && !may_fail) {
    std::string tail = read_text(log);
    if (tail.size() > 600) tail = "..." + tail.substr(tail.size() - 600);
    throw EnvironmentError(fmt::format("adaptation: '{}' failed with status {}: {}", argv[0], rc, tail));
  }
  return rc;
}

// A value of the model's feat.params ("-model ptm" → "ptm"), or `fallback`.
std::string feat_param(const std::string& params, const std::string& key, const std::string& fallback) {
  std::istringstream in(params);
  std::string k, v;
  while (in >> k) {
    if (!(in >> v)) break;
    if (k == key) return v;
  }
  return fallback;
}

// PocketSphinx ships the mixture weights quantized (sendump: one byte a weight, -log base 1.0001 shifted); Baum-Welch
// and MAP need them as floats (mixture_weights, sphinxtrain's format). This writes the one from the other.
void sendump_to_mixture_weights(const fs::path& sendump, const fs::path& out) {
  std::ifstream in(sendump, std::ios::binary);
  if (!in) throw EnvironmentError(fmt::format("adaptation: cannot read '{}'", sendump.string()));
  bool swap = false;
  auto read_u32 = [&]() {
    std::uint32_t v = 0;
    if (!in.read(reinterpret_cast<char*>(&v), 4)) throw InputError(fmt::format("adaptation: '{}' is truncated", sendump.string()));
    if (swap) v = __builtin_bswap32(v);
    return v;
  };
  bool order_known = false;
  auto read_length = [&]() {
    std::uint32_t n = read_u32();
    if (!order_known && n > 65536) {  // the title's length decides the byte order, once (as PocketSphinx does)
      swap = true;
      n = __builtin_bswap32(n);
    }
    order_known = true;
    if (n > 65536) throw InputError(fmt::format("adaptation: '{}' is not a sendump file", sendump.string()));
    return n;
  };
  auto read_string = [&]() -> std::optional<std::string> {
    const std::uint32_t n = read_length();
    if (n == 0) return std::nullopt;
    std::string s(n, '\0');
    if (!in.read(s.data(), n)) throw InputError(fmt::format("adaptation: '{}' is truncated", sendump.string()));
    s.pop_back();  // its terminating zero
    return s;
  };
  read_string();  // the title
  int shift = 10, features = 1, clusters = 0;
  while (auto header = read_string()) {
    std::istringstream h(*header);
    std::string key;
    int value = 0;
    if (!(h >> key >> value)) continue;
    if (key == "mixw_shift") shift = value;
    if (key == "feature_count") features = value;
    if (key == "cluster_count") clusters = value;
  }
  if (clusters != 0)
    throw InputError(fmt::format("adaptation: '{}' holds clustered weights, which ris cannot expand", sendump.string()));
  const std::uint32_t codewords = read_u32(), senones = read_u32();
  if (features < 1 || features > 8 || codewords == 0 || codewords > 4096 || senones == 0 || senones > 1'000'000)
    throw InputError(fmt::format("adaptation: '{}' declares {} features × {} codewords × {} senones", sendump.string(),
                                 features, codewords, senones));
  // Stored feature by feature, codeword by codeword, a byte per senone; written senone, feature, codeword.
  std::vector<float> w(std::size_t(senones) * features * codewords);
  std::vector<unsigned char> row(senones);
  for (int f = 0; f < features; ++f)
    for (std::uint32_t c = 0; c < codewords; ++c) {
      if (!in.read(reinterpret_cast<char*>(row.data()), senones))
        throw InputError(fmt::format("adaptation: '{}' is truncated", sendump.string()));
      for (std::uint32_t s = 0; s < senones; ++s)
        w[(std::size_t(s) * features + f) * codewords + c] = float(std::pow(1.0001, -double(int(row[s]) << shift)));
    }
  for (std::size_t k = 0; k < w.size(); k += codewords) {
    double total = 0.0;
    for (std::uint32_t c = 0; c < codewords; ++c) total += w[k + c];
    if (total > 0)
      for (std::uint32_t c = 0; c < codewords; ++c) w[k + c] = float(w[k + c] / total);
  }
  std::ofstream o(out, std::ios::binary);
  std::string header = "s3\nversion 1.0\n";
  const std::size_t pad = (header.size() + std::strlen("endhdr\n")) & 3;
  header += std::string(pad ? 4 - pad : 0, ' ') + "endhdr\n";
  o.write(header.data(), std::streamsize(header.size()));
  const std::uint32_t dims[5] = {0x11223344u, senones, std::uint32_t(features), codewords, std::uint32_t(w.size())};
  o.write(reinterpret_cast<const char*>(dims), sizeof dims);
  o.write(reinterpret_cast<const char*>(w.data()), std::streamsize(w.size() * sizeof(float)));
  if (!o) throw EnvironmentError(fmt::format("adaptation: cannot write '{}'", out.string()));
}

// `audio` between two stretches of faint noise (the alignment begins and ends in silence, which a prompt cut
// tight to its speech lacks; pure zeros would give the features log(0)).
Audio padded(const Audio& audio, double seconds, std::size_t seed) {
  const std::size_t n = std::size_t(seconds * audio.sample_rate);
  Audio out;
  out.sample_rate = audio.sample_rate;
  out.samples.reserve(audio.samples.size() + 2 * n);
  std::mt19937 rng(std::uint32_t(seed + 1));
  std::uniform_int_distribution<int> faint(-3, 3);
  for (std::size_t i = 0; i < n; ++i) out.samples.push_back(std::int16_t(faint(rng)));
  out.samples.insert(out.samples.end(), audio.samples.begin(), audio.samples.end());
  for (std::size_t i = 0; i < n; ++i) out.samples.push_back(std::int16_t(faint(rng)));
  return out;
}

std::vector<std::string> split_words(const std::string& text) {
  std::istringstream in(text);
  std::vector<std::string> out;
  for (std::string w; in >> w;) out.push_back(w);
  return out;
}

}  // namespace

AdaptationResult adapt_acoustic_model(const std::vector<EnrollmentUtterance>& utterances, const fs::path& out_dir_in,
                                      const AdaptationParams& params) {
  params.validate();
  // "out/model/" is the folder "out/model".
  fs::path out_dir = out_dir_in.lexically_normal();
  if (!out_dir.empty() && out_dir.filename().empty()) out_dir = out_dir.parent_path();
  const auto start = std::chrono::steady_clock::now();
  if (utterances.empty()) throw InputError("adaptation: no prompt was read");
  if (out_dir.empty()) throw InputError("adaptation: no folder to write the adapted model to");
  // Only an adapted model (or an empty folder) is ever replaced: never a folder of something else.
  if (fs::exists(out_dir) && !(fs::is_directory(out_dir) && fs::is_empty(out_dir)) &&
      !fs::is_regular_file(out_dir / "adaptation.json"))
    throw InputError(fmt::format("adaptation: '{}' exists and is not an adapted model (it has no adaptation.json); "
                                 "give another folder",
                                 out_dir.string()));
  const fs::path base = params.base_model;
  for (const char* file : {"mdef", "means", "variances", "transition_matrices", "feat.params", "noisedict"})
    if (!fs::is_regular_file(base / file))
      throw EnvironmentError(
          fmt::format("adaptation: the model '{}' has no '{}' (install pocketsphinx-en-us)", base.string(), file));
  const bool has_mixw = fs::is_regular_file(base / "mixture_weights");
  if (!has_mixw && !fs::is_regular_file(base / "sendump"))
    throw EnvironmentError(fmt::format("adaptation: the model '{}' has no mixture weights", base.string()));
  const std::string tool = params.method == "map" ? "map_adapt" : "mllr_solve";
  for (const std::string& t : {std::string("bw"), tool})
    if (!fs::is_regular_file(fs::path(params.sphinxtrain_dir) / t))
      throw EnvironmentError(
          fmt::format("adaptation: '{}' is not in '{}' (install sphinxtrain)", t, params.sphinxtrain_dir));

  // Every word read must have a pronunciation: the alignment needs it.
  std::optional<PronouncingDictionary> other;
  if (params.dictionary != PronouncingDictionary::cmu_path()) other.emplace(params.dictionary);
  const PronouncingDictionary& own = other ? *other : PronouncingDictionary::cmu();
  AdaptationResult result;
  result.method = params.method;
  result.utterances = int(utterances.size());
  for (std::size_t i = 0; i < utterances.size(); ++i) {
    const auto words = split_words(utterances[i].text);
    if (words.empty()) throw InputError(fmt::format("adaptation: prompt {} has no text", i + 1));
    for (const auto& w : words)
      if (own.pronunciations(w).empty())
        throw InputError(fmt::format("adaptation: prompt {} says '{}', which the dictionary '{}' cannot pronounce", i + 1,
                                     w, params.dictionary));
  }

  const std::string tag = fmt::format("{}", ::getpid());
  fs::create_directories(out_dir.parent_path().empty() ? fs::path(".") : out_dir.parent_path());
  ScratchDir work(out_dir.string() + ".work-" + tag);
  ScratchDir staging(out_dir.string() + ".new-" + tag);

  // The prompts as 16 kHz WAV files, with sphinxtrain's control and transcription files.
  std::ofstream fileids(work.path / "enroll.fileids"), transcription(work.path / "enroll.transcription");
  std::vector<std::string> ids;
  for (std::size_t i = 0; i < utterances.size(); ++i) {
    const Audio audio = utterances[i].audio.sample_rate == 16000 ? utterances[i].audio : resample(utterances[i].audio, 16000);
    const AudioCheck check = check_audio(audio);
    if (check.status != AudioStatus::ok)
      throw InputError(fmt::format("adaptation: prompt {} ('{}'): {}", i + 1, utterances[i].text, check.message));
    result.audio_seconds += audio.seconds();
    const std::string id = fmt::format("p{:04d}", i);
    write_wav(work.path / (id + ".wav"), padded(audio, params.pad_s, i));
    fileids << id << "\n";
    transcription << "<s> " << utterances[i].text << " </s> (" << id << ")\n";
    ids.push_back(id);
  }
  fileids.close();
  transcription.close();
  if (!fileids || !transcription)
    throw EnvironmentError(fmt::format("adaptation: cannot write the prompts' lists in '{}'", work.path.string()));

  // The model as sphinxtrain reads it: a text model definition and float mixture weights.
  const fs::path mdef_text = work.path / "mdef.txt";
  run_tool({"pocketsphinx_mdef_convert", "-text", (base / "mdef").string(), mdef_text.string()}, work.path / "mdef.log",
           "pocketsphinx");
  const fs::path mixw = has_mixw ? base / "mixture_weights" : work.path / "mixture_weights";
  if (!has_mixw) sendump_to_mixture_weights(base / "sendump", mixw);
  const std::string feat = read_text(base / "feat.params");
  const std::string model_type = feat_param(feat, "-model", "cont");
  const std::string ts2cb = model_type == "ptm" ? ".ptm." : model_type == "semi" ? ".semi." : ".cont.";

  run_tool({"sphinx_fe", "-argfile", (base / "feat.params").string(), "-samprate", "16000", "-c",
            (work.path / "enroll.fileids").string(), "-di", work.path.string(), "-do", work.path.string(), "-ei", "wav",
            "-eo", "mfc", "-mswav", "yes"},
           work.path / "fe.log", "sphinxbase-utils");
  const fs::path accum = work.path / "accum";
  const fs::path bw_log = work.path / "bw.log";
  // Baum-Welch at the wide beam; at bw's own when the wide one trips its assertion on a prompt (it aborts).
  auto baum_welch = [&](const std::string& beam) {
    fs::remove_all(accum);
    fs::create_directories(accum);
    std::vector<std::string> args{
        (fs::path(params.sphinxtrain_dir) / "bw").string(), "-moddeffn", mdef_text.string(), "-ts2cbfn", ts2cb,
        "-meanfn", (base / "means").string(), "-varfn", (base / "variances").string(), "-mixwfn", mixw.string(),
        "-tmatfn", (base / "transition_matrices").string(), "-feat", feat_param(feat, "-feat", "1s_c_d_dd"),
        // the cepstral mean as the Recognizer takes it (-cmn current)
        "-cmn", "current", "-agc", feat_param(feat, "-agc", "none"), "-varnorm", feat_param(feat, "-varnorm", "no"),
        "-dictfn", params.dictionary, "-fdictfn", (base / "noisedict").string(), "-ctlfn",
        (work.path / "enroll.fileids").string(), "-lsnfn", (work.path / "enroll.transcription").string(), "-cepdir",
        work.path.string(), "-accumdir", accum.string(), "-abeam", beam, "-bbeam", beam};
    if (const std::string sv = feat_param(feat, "-svspec", ""); !sv.empty()) {
      args.push_back("-svspec");
      args.push_back(sv);
    }
    return args;
  };
  if (run_tool(baum_welch(fmt::format("{:g}", params.beam)), bw_log, "sphinxtrain", true) != 0)
    run_tool(baum_welch("1e-100"), bw_log, "sphinxtrain");
  // bw names the prompts it could not align ("p0003 ignored").
  const std::string log = read_text(bw_log);
  for (std::size_t i = 0; i < ids.size(); ++i)
    if (log.find(" " + ids[i] + " ignored") != std::string::npos) result.unaligned.push_back(utterances[i].text);
  result.aligned = result.utterances - int(result.unaligned.size());
  if (result.aligned == 0 || result.aligned < params.min_aligned_fraction * result.utterances)
    throw InputError(fmt::format(
        "adaptation: only {} of {} prompts matched their text (is the text what was said?); the first unmatched: '{}'",
        result.aligned, result.utterances, result.unaligned.empty() ? "" : result.unaligned.front()));

  for (const char* file : {"mdef", "feat.params", "noisedict"}) fs::copy_file(base / file, staging.path / file);
  if (params.method == "map") {
    run_tool({(fs::path(params.sphinxtrain_dir) / "map_adapt").string(), "-moddeffn", mdef_text.string(), "-ts2cbfn",
              ts2cb, "-meanfn", (base / "means").string(), "-varfn", (base / "variances").string(), "-mixwfn",
              mixw.string(), "-tmatfn", (base / "transition_matrices").string(), "-accumdir", accum.string(),
              "-mapmeanfn", (staging.path / "means").string(), "-mapvarfn", (staging.path / "variances").string(),
              "-mapmixwfn", (staging.path / "mixture_weights").string(), "-maptmatfn",
              (staging.path / "transition_matrices").string()},
             work.path / "map.log", "sphinxtrain");
  } else {
    run_tool({(fs::path(params.sphinxtrain_dir) / "mllr_solve").string(), "-meanfn", (base / "means").string(),
              "-varfn", (base / "variances").string(), "-outmllrfn", (staging.path / "mllr_matrix").string(),
              "-accumdir", accum.string()},
             work.path / "mllr.log", "sphinxtrain");
    for (const char* file : {"means", "variances", "transition_matrices"}) fs::copy_file(base / file, staging.path / file);
    fs::copy_file(has_mixw ? base / "mixture_weights" : base / "sendump",
                  staging.path / (has_mixw ? "mixture_weights" : "sendump"));
  }
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  nlohmann::json about = result.to_json();
  about.erase("model_dir");
  about["base_model"] = base.string();
  about["dictionary"] = params.dictionary;
  {
    std::ofstream about_file(staging.path / "adaptation.json");
    about_file << about.dump(2) << "\n";
    about_file.close();
    if (!about_file) throw EnvironmentError(fmt::format("adaptation: cannot write '{}'", (staging.path / "adaptation.json").string()));
  }

  // The new model replaces the old one whole: the old is moved aside first and removed last.
  const fs::path old = out_dir.string() + ".old-" + tag;
  std::error_code ignored;
  fs::remove_all(old, ignored);  // a leftover of an earlier process of the same number
  const bool existed = fs::exists(out_dir);
  if (existed) fs::rename(out_dir, old);
  try {
    fs::rename(staging.path, out_dir);
  } catch (...) {
    if (existed) fs::rename(old, out_dir, ignored);  // the old model back where it was
    throw;
  }
  staging.path.clear();
  if (existed) fs::remove_all(old, ignored);
  result.model_dir = out_dir;
  return result;
}

AdaptationResult enroll_voices(const std::vector<Voice>& voices, const std::vector<std::string>& prompts,
                               const fs::path& out_dir, const AdaptationParams& params) {
  if (voices.empty()) throw InputError("enrollment: no voice to read the prompts");
  const Synthesizer synthesizer;
  std::vector<EnrollmentUtterance> read;
  for (std::size_t i = 0; i < prompts.size(); ++i)
    read.push_back({synthesizer.speak(prompts[i], voices[i % voices.size()]), prompts[i]});
  return adapt_acoustic_model(read, out_dir, params);
}

const std::vector<std::string>& domain_prompt_words() {
  static const std::vector<std::string> words = [] {
    std::vector<std::string> out;
    const auto& cmu = PronouncingDictionary::cmu();
    for (const auto& w : DomainLexicon::wordnet().words())
      if (w.size() >= 3 && w.find_first_not_of("abcdefghijklmnopqrstuvwxyz") == std::string::npos &&
          !cmu.pronunciations(w).empty())
        out.push_back(w);
    return out;
  }();
  return words;
}

std::vector<std::string> enrollment_prompts(const PromptParams& params) {
  if (params.count < 1 || params.count > 10000)
    throw InputError(fmt::format("enrollment: count = {} must be in 1..10000", params.count));
  if (!(params.other_share >= 0.0 && params.other_share <= 1.0))
    throw InputError(fmt::format("enrollment: other_share = {} must be in [0, 1]", params.other_share));
  const std::set<std::string> avoid(params.avoid.begin(), params.avoid.end());
  std::vector<std::string> words, others;
  for (const auto& w : params.words)
    if (!avoid.count(w)) words.push_back(w);
  for (const auto& w : params.other_words)
    if (!avoid.count(w)) others.push_back(w);
  if (words.empty() && others.empty()) throw InputError("enrollment: no word left to say in the prompts");
  if (words.empty()) words = others;
  std::mt19937_64 rng(params.seed);
  auto pick = [&](const std::vector<std::string>& v) {
    return v[std::uniform_int_distribution<std::size_t>(0, v.size() - 1)(rng)];
  };
  auto description = [&]() {
    std::vector<std::string> parts;
    const int n = std::uniform_int_distribution<int>(1, 3)(rng);
    for (int i = 0; i < n; ++i) parts.push_back(pick(words));
    if (!others.empty() && std::bernoulli_distribution(params.other_share)(rng)) parts.insert(parts.begin(), pick(others));
    return join_words(parts);
  };
  auto article = [](const std::string& d) { return std::string("aeiou").find(d[0]) != std::string::npos ? "an " : "a "; };
  auto draw = [&]() -> std::string {
    const std::string d = description();
    switch (std::uniform_int_distribution<int>(0, 9)(rng)) {
      case 0: case 1: case 2: return "this is " + std::string(article(d)) + d;
      case 3: case 4: case 5: return "touch the " + d;
      case 6: return "touch the " + d + " and the " + description();
      case 7: return "imagine " + std::string(article(d)) + d;
      case 8:
        if (!avoid.count("yes") && !avoid.count("no")) return std::uniform_int_distribution<int>(0, 1)(rng) ? "yes" : "no";
        [[fallthrough]];
      default: return "this is the " + d;
    }
  };
  // A test's own sentence is drawn again.
  const std::set<std::string> avoided(params.avoid_sentences.begin(), params.avoid_sentences.end());
  std::vector<std::string> prompts;
  for (int tries = 0; int(prompts.size()) < params.count;) {
    if (++tries > 100 * params.count)
      throw InputError("enrollment: the sentences to avoid leave too few prompts to choose from");
    std::string prompt = draw();
    if (!avoided.count(prompt)) prompts.push_back(std::move(prompt));
  }
  return prompts;
}

}  // namespace ris::speech
