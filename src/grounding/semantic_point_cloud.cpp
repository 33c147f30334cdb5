#include "ris/grounding/semantic_point_cloud.h"

#include <algorithm>
#include <cassert>
#include <atomic>
#include <chrono>
#include <cmath>
#include <ctime>
#include <fmt/format.h>

#include "ris/core/error.h"
#include "ris/core/text.h"

namespace ris::grounding {

namespace {

std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}

}  // namespace

std::string utc_now() {
  const auto now = std::chrono::system_clock::now();
  const std::time_t t = std::chrono::system_clock::to_time_t(now);
  const auto ms = std::chrono::duration_cast<std::chrono::milliseconds>(now.time_since_epoch()).count() % 1000;
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%S", &tm);
  return fmt::format("{}.{:03d}Z", buf, static_cast<int>(ms));
}

std::uint64_t SemanticPointCloud::InstanceId::next() {
  static std::atomic<std::uint64_t> counter{0};
  return ++counter;
}

SemanticPointCloud::SemanticPointCloud(features::FeatureSchema schema) : schema_(std::move(schema)) {}

std::string SemanticPointCloud::canonical_word(const std::string& word) {
  if (word.empty()) throw InputError("a word is empty");
  if (word.size() > kMaxWordBytes)
    throw InputError(fmt::format("word '{}' is longer than {} bytes", printable(word, 40), kMaxWordBytes));
  std::string out;
  out.reserve(word.size());
  char32_t cp = 0;
  for (std::size_t i = 0; i < word.size();) {
    const std::size_t len = utf8_sequence(word, i, cp);
    if (len == 0)
      throw InputError(fmt::format("word '{}' is not valid UTF-8 (byte {}: overlong forms, surrogates, code points "
                                   "above U+10FFFF and truncated sequences are refused)",
                                   printable(word), i));
    const auto c = static_cast<unsigned char>(word[i]);
    if (len == 1 && (std::isspace(c) || std::iscntrl(c))) {
      throw InputError("word '" + printable(word) + "' contains whitespace or a control character");
    }
    // ASCII letters are lower-cased; other characters are kept as they are.
    if (len == 1) {
      out.push_back(static_cast<char>(std::tolower(c)));
    } else {
      out.append(word, i, len);
    }
    i += len;
  }
  return out;
}

void SemanticPointCloud::check(const std::vector<std::string>& words, const Eigen::Ref<const Eigen::VectorXd>& f,
                               const PushOptions& options) const {
  if (words.empty()) throw InputError("a push needs at least one word");
  for (const std::string& w : words) {
    if (!options.stored) canonical_word(w);
    else if (w.empty()) throw InputError("a word is empty");
  }
  const auto len = static_cast<std::size_t>(f.size());
  if (len == 0) throw InputError("a push needs at least one feature");
  for (std::size_t i = 0; i < len; ++i) {
    if (!std::isfinite(f[static_cast<Eigen::Index>(i)])) {
      const std::string name = i < schema_.size() ? " ('" + schema_[i].name + "')" : "";
      throw InputError(fmt::format("feature {}{} is {}, expected a finite number", i, name,
                                   f[static_cast<Eigen::Index>(i)]));
    }
  }
  const std::size_t n = dimension();
  if (pushes_.empty()) {
    if (!schema_.empty() && len != n) {
      throw InputError(fmt::format("push has {} features but the declared schema has {}", len, n));
    }
    return;
  }
  if (len == n) return;
  if (len > n && options.allow_growth) return;
  if (len > n) {
    throw InputError(fmt::format("push has {} features but the Feature Space has dimension {}; "
                                 "allow growth explicitly to extend it",
                                 len, n));
  }
  throw InputError(fmt::format("push has {} features but the Feature Space has dimension {}", len, n));
}

std::int64_t SemanticPointCloud::push(const std::vector<std::string>& words,
                                      const Eigen::Ref<const Eigen::VectorXd>& features, Provenance provenance,
                                      const PushOptions& options) {
  check(words, features, options);
  if (provenance.time_utc.empty()) provenance.time_utc = utc_now();
  Push p;
  p.id = pushes_.empty() ? 1 : pushes_.back().id + 1;
  p.words = words;
  p.features = features;
  p.provenance = std::move(provenance);
  append(std::move(p), options);
  return pushes_.back().id;
}

void SemanticPointCloud::restore(Push push, const PushOptions& options) {
  check(push.words, push.features, options);
  if (!pushes_.empty() && push.id <= pushes_.back().id) {
    throw InputError(fmt::format("push id {} is not above the last id {}", push.id, pushes_.back().id));
  }
  if (push.id <= 0) throw InputError(fmt::format("push id {} is not positive", push.id));
  append(std::move(push), options);
}

void SemanticPointCloud::append(Push push, const PushOptions& options) {
  const auto len = static_cast<std::size_t>(push.features.size());
  const bool grows = len > schema_.size();
  if (grows) schema_ = schema_.extended(len);
  const auto push_index = static_cast<std::uint32_t>(pushes_.size());
  std::vector<WordId> ids;
  for (std::string& w : push.words) {
    if (!options.stored) w = canonical_word(w);  // a stored word is kept as it was taught
    auto [it, inserted] = word_index_.try_emplace(w, static_cast<WordId>(words_.size()));
    if (inserted) words_.push_back(WordEntry{w, {}, 0});
    WordEntry& entry = words_[it->second];
    entry.points.push_back(static_cast<std::uint32_t>(points_.size()));
    ++entry.revision;
    points_.push_back(SemanticPoint{push_index, it->second});
    ids.push_back(it->second);
  }
  push_word_ids_.push_back(std::move(ids));
  pushes_.push_back(std::move(push));
  ++revision_;
  if (grows) {
    // Every earlier push is now shorter than n: all words so far have imputed features.
    incomplete_words_.clear();
    for (WordId w = 0; w < words_.size(); ++w) {
      bool old = false;
      for (std::uint32_t p : words_[w].points) old = old || points_[p].push + 1 < pushes_.size();
      if (old) incomplete_words_.push_back(w);
    }
    renormalize();
  } else {
    const std::size_t n = schema_.normalized_size();
    normalized_.resize(pushes_.size() * n);
    schema_.normalize(pushes_.back().features, Eigen::Map<Eigen::VectorXd>(normalized_.data() + (pushes_.size() - 1) * n,
                                                                            static_cast<Eigen::Index>(n)));
  }
  for (WordId w : incomplete_words_) ++words_[w].revision;
}

void SemanticPointCloud::renormalize() {
  const std::size_t n = schema_.normalized_size();
  normalized_.assign(pushes_.size() * n, 0.0);
  for (std::size_t i = 0; i < pushes_.size(); ++i) {
    if (static_cast<std::size_t>(pushes_[i].features.size()) != schema_.size()) continue;
    schema_.normalize(pushes_[i].features, Eigen::Map<Eigen::VectorXd>(normalized_.data() + i * n, static_cast<Eigen::Index>(n)));
  }
}

void SemanticPointCloud::set_schema(features::FeatureSchema schema) {
  if (!pushes_.empty() && schema.size() != dimension()) {
    throw InputError(fmt::format("schema has {} features but the Feature Space has dimension {}", schema.size(),
                                 dimension()));
  }
  schema_ = std::move(schema);
  renormalize();
  ++revision_;
  for (WordEntry& w : words_) ++w.revision;
}

WordId SemanticPointCloud::word_id(const std::string& word) const {
  const std::string w = canonical_word(word);
  auto it = word_index_.find(w);
  if (it != word_index_.end()) return it->second;
  std::string message = "unknown word '" + w + "'";
  if (words_.empty()) {
    message += ": the dictionary is empty (nothing has been taught yet)";
  } else {
    const std::vector<std::string> near = nearest_words(w, 3);
    message += "; nearest known words: ";
    for (std::size_t i = 0; i < near.size(); ++i) message += (i ? ", " : "") + near[i];
  }
  throw UnknownWordError(w, message);
}

bool SemanticPointCloud::contains(const std::string& word) const {
  try {
    return word_index_.count(canonical_word(word)) > 0;
  } catch (const InputError&) {
    return false;
  }
}

std::vector<std::pair<std::string, std::size_t>> SemanticPointCloud::dictionary() const {
  std::vector<std::pair<std::string, std::size_t>> out;
  out.reserve(words_.size());
  for (const WordEntry& w : words_) out.emplace_back(w.text, w.points.size());
  std::sort(out.begin(), out.end());
  return out;
}

std::vector<std::string> SemanticPointCloud::words() const {
  std::vector<std::string> out;
  out.reserve(words_.size());
  for (const WordEntry& w : words_) out.push_back(w.text);
  std::sort(out.begin(), out.end());
  return out;
}

std::vector<std::string> SemanticPointCloud::nearest_words(const std::string& word, std::size_t k) const {
  std::vector<std::pair<std::size_t, std::string>> scored;
  for (const WordEntry& w : words_) scored.emplace_back(edit_distance(word, w.text), w.text);
  std::sort(scored.begin(), scored.end());
  std::vector<std::string> out;
  for (std::size_t i = 0; i < scored.size() && i < k; ++i) out.push_back(scored[i].second);
  return out;
}

std::vector<WordId> SemanticPointCloud::accompanying(std::uint32_t point) const {
  assert(point < points_.size());
  const SemanticPoint& p = points_[point];
  const std::vector<WordId>& ids = push_word_ids_[p.push];
  std::vector<WordId> out;
  bool skipped = false;  // drop exactly one occurrence: the point's own
  for (WordId id : ids) {
    if (id == p.word && !skipped) {
      skipped = true;
      continue;
    }
    out.push_back(id);
  }
  return out;
}

std::size_t SemanticPointCloud::accompanying_count(std::uint32_t point, WordId w) const {
  const SemanticPoint& p = points_[point];
  const std::vector<WordId>& ids = push_word_ids_[p.push];
  const auto n = static_cast<std::size_t>(std::count(ids.begin(), ids.end(), w));
  return w == p.word ? n - 1 : n;
}

Eigen::VectorXd SemanticPointCloud::push_means(const std::vector<std::uint32_t>* pushes) const {
  const std::size_t n = dimension();
  Eigen::VectorXd sum = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(n));
  Eigen::VectorXd count = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(n));
  auto add = [&](std::size_t i) {
    const Eigen::VectorXd& f = pushes_[i].features;
    sum.head(f.size()) += f;
    count.head(f.size()).array() += 1.0;
  };
  if (pushes) {
    for (std::uint32_t i : *pushes) add(i);
  } else {
    for (std::size_t i = 0; i < pushes_.size(); ++i) add(i);
  }
  Eigen::VectorXd mean(static_cast<Eigen::Index>(n));
  for (Eigen::Index j = 0; j < mean.size(); ++j) mean[j] = count[j] > 0 ? sum[j] / count[j] : 0.0;
  return mean;
}

Eigen::VectorXd SemanticPointCloud::completed(std::size_t i, const Eigen::VectorXd& means) const {
  const Eigen::VectorXd& f = pushes_[i].features;
  if (static_cast<std::size_t>(f.size()) == dimension()) return f;
  Eigen::VectorXd out = means;
  out.head(f.size()) = f;
  return out;
}

Eigen::VectorXd SemanticPointCloud::imputation_means(WordId w) const {
  std::vector<std::uint32_t> word_pushes;
  for (std::uint32_t p : words_[w].points) word_pushes.push_back(points_[p].push);
  Eigen::VectorXd means = push_means(&word_pushes);
  const Eigen::VectorXd cloud = push_means(nullptr);
  // Features that no push of the word has fall back to the cloud mean.
  for (Eigen::Index j = 0; j < means.size(); ++j) {
    bool any = false;
    for (std::uint32_t p : word_pushes) any = any || pushes_[p].features.size() > j;
    if (!any) means[j] = cloud[j];
  }
  return means;
}

Eigen::VectorXd SemanticPointCloud::features(std::uint32_t point) const {
  assert(point < points_.size());
  const std::size_t i = points_[point].push;
  if (static_cast<std::size_t>(pushes_[i].features.size()) == dimension()) return pushes_[i].features;
  return completed(i, imputation_means(points_[point].word));
}

Eigen::MatrixXd SemanticPointCloud::normalized_points(WordId id) const {
  assert(id < words_.size());
  const std::vector<std::uint32_t>& pts = words_[id].points;
  const auto n = static_cast<Eigen::Index>(schema_.normalized_size());
  Eigen::MatrixXd out(static_cast<Eigen::Index>(pts.size()), n);
  bool complete = true;
  for (std::uint32_t p : pts) complete = complete && pushes_[points_[p].push].features.size() == static_cast<Eigen::Index>(schema_.size());
  Eigen::VectorXd z(n);
  if (complete) {
    double* dst = out.data();
    const auto rows = static_cast<Eigen::Index>(pts.size());
    for (Eigen::Index r = 0; r < rows; ++r) {
      const double* src = normalized_.data() + points_[pts[static_cast<std::size_t>(r)]].push * n;
      for (Eigen::Index c = 0; c < n; ++c) dst[c * rows + r] = src[c];
    }
    return out;
  }
  const Eigen::VectorXd means = imputation_means(id);
  for (std::size_t r = 0; r < pts.size(); ++r) {
    schema_.normalize(completed(points_[pts[r]].push, means), z);
    out.row(static_cast<Eigen::Index>(r)) = z.transpose();
  }
  return out;
}

Eigen::MatrixXd SemanticPointCloud::normalized_pushes() const {
  const auto n = static_cast<Eigen::Index>(schema_.normalized_size());
  Eigen::MatrixXd out(static_cast<Eigen::Index>(pushes_.size()), n);
  const Eigen::VectorXd means = push_means(nullptr);
  Eigen::VectorXd z(n);
  for (std::size_t i = 0; i < pushes_.size(); ++i) {
    schema_.normalize(completed(i, means), z);
    out.row(static_cast<Eigen::Index>(i)) = z.transpose();
  }
  return out;
}

}  // namespace ris::grounding
