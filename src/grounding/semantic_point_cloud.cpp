#include "ris/grounding/semantic_point_cloud.h"

#include <algorithm>
#include <cassert>
#include <atomic>
#include <bit>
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

CloudTotals::CloudTotals(const features::FeatureSchema& schema)
    : count(Eigen::VectorXd::Zero(static_cast<Eigen::Index>(schema.size()))),
      sum(Eigen::VectorXd::Zero(static_cast<Eigen::Index>(schema.size()))),
      normalized_sum(Eigen::VectorXd::Zero(static_cast<Eigen::Index>(schema.normalized_size()))),
      normalized_sum_sq(Eigen::VectorXd::Zero(static_cast<Eigen::Index>(schema.normalized_size()))) {}

void CloudTotals::add(const features::FeatureSchema& schema, const Eigen::Ref<const Eigen::VectorXd>& raw) {
  const auto len = raw.size();
  assert(static_cast<std::size_t>(len) <= schema.size() && count.size() == static_cast<Eigen::Index>(schema.size()));
  ++pushes;
  count.head(len).array() += 1.0;
  sum.head(len) += raw;
  // The push normalized as the schema does it (a shorter one padded with lo, whose dimensions are not added).
  Eigen::VectorXd full(static_cast<Eigen::Index>(schema.size()));
  for (std::size_t i = 0; i < schema.size(); ++i)
    full[static_cast<Eigen::Index>(i)] = static_cast<Eigen::Index>(i) < len ? raw[static_cast<Eigen::Index>(i)] : schema[i].lo;
  const Eigen::VectorXd z = schema.normalize(full);
  Eigen::Index k = 0;
  for (std::size_t i = 0; i < schema.size(); ++i) {
    const Eigen::Index width = schema[i].periodic ? 2 : 1;
    if (static_cast<Eigen::Index>(i) < len) {
      normalized_sum.segment(k, width) += z.segment(k, width);
      normalized_sum_sq.segment(k, width) += z.segment(k, width).cwiseAbs2();
    }
    k += width;
  }
}

Eigen::VectorXd CloudTotals::means() const {
  Eigen::VectorXd mean(count.size());
  for (Eigen::Index j = 0; j < mean.size(); ++j) mean[j] = count[j] > 0 ? sum[j] / count[j] : 0.0;
  return mean;
}

Eigen::VectorXd CloudTotals::normalized_variance(const features::FeatureSchema& schema) const {
  Eigen::VectorXd var = Eigen::VectorXd::Zero(normalized_sum.size());
  if (pushes == 0) return var;
  const Eigen::VectorXd imputed = schema.normalize(means());  // what a push lacking a feature counts as
  const double n = static_cast<double>(pushes);
  Eigen::Index k = 0;
  for (std::size_t i = 0; i < schema.size(); ++i) {
    const double missing = n - count[static_cast<Eigen::Index>(i)];
    for (Eigen::Index d = k; d < k + (schema[i].periodic ? 2 : 1); ++d) {
      const double mean = (normalized_sum[d] + missing * imputed[d]) / n;
      const double mean_sq = (normalized_sum_sq[d] + missing * imputed[d] * imputed[d]) / n;
      var[d] = std::max(mean_sq - mean * mean, 0.0);
    }
    k += schema[i].periodic ? 2 : 1;
  }
  return var;
}

std::string CloudTotals::encode() const {
  std::vector<double> values{static_cast<double>(pushes), static_cast<double>(count.size()),
                             static_cast<double>(normalized_sum.size())};
  for (const Eigen::VectorXd* v : {&count, &sum, &normalized_sum, &normalized_sum_sq})
    values.insert(values.end(), v->data(), v->data() + v->size());
  std::string out(values.size() * 8, '\0');
  for (std::size_t i = 0; i < values.size(); ++i) {
    const auto bits = std::bit_cast<std::uint64_t>(values[i]);
    for (int b = 0; b < 8; ++b) out[i * 8 + static_cast<std::size_t>(b)] = static_cast<char>((bits >> (8 * b)) & 0xff);
  }
  return out;
}

CloudTotals CloudTotals::decode(const std::string& bytes, const features::FeatureSchema& schema) {
  const std::size_t n = schema.size(), m = schema.normalized_size();
  const std::size_t expected = 3 + 2 * n + 2 * m;
  if (bytes.size() != expected * 8) {
    throw InputError(fmt::format("the cloud totals hold {} bytes, expected {} for a schema of {} features",
                                 bytes.size(), expected * 8, n));
  }
  std::vector<double> v(expected);
  for (std::size_t i = 0; i < expected; ++i) {
    std::uint64_t bits = 0;
    for (int b = 0; b < 8; ++b) bits |= std::uint64_t{static_cast<unsigned char>(bytes[i * 8 + static_cast<std::size_t>(b)])} << (8 * b);
    v[i] = std::bit_cast<double>(bits);
  }
  if (v[1] != static_cast<double>(n) || v[2] != static_cast<double>(m) || !(v[0] >= 0) || v[0] != std::floor(v[0])) {
    throw InputError(fmt::format("the cloud totals describe {} pushes of {} features ({} normalized), expected {} ({})",
                                 v[0], v[1], v[2], n, m));
  }
  CloudTotals t(schema);
  t.pushes = static_cast<std::size_t>(v[0]);
  std::size_t at = 3;
  for (Eigen::VectorXd* out : {&t.count, &t.sum, &t.normalized_sum, &t.normalized_sum_sq})
    for (Eigen::Index j = 0; j < out->size(); ++j) (*out)[j] = v[at++];
  return t;
}

SemanticPointCloud::SemanticPointCloud(features::FeatureSchema schema)
    : schema_(std::move(schema)), totals_(schema_) {}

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

void SemanticPointCloud::check_push(const features::FeatureSchema& schema, bool empty,
                                    const std::vector<std::string>& words, const Eigen::Ref<const Eigen::VectorXd>& f,
                                    const PushOptions& options) {
  if (words.empty()) throw InputError("a push needs at least one word");
  for (const std::string& w : words) {
    if (!options.stored) canonical_word(w);
    else if (w.empty()) throw InputError("a word is empty");
  }
  const auto len = static_cast<std::size_t>(f.size());
  if (len == 0) throw InputError("a push needs at least one feature");
  for (std::size_t i = 0; i < len; ++i) {
    const double x = f[static_cast<Eigen::Index>(i)];
    const std::string name = i < schema.size() ? " ('" + schema[i].name + "')" : "";
    if (!std::isfinite(x)) {
      throw InputError(fmt::format("feature {}{} is {}, expected a finite number", i, name, x));
    }
    // A stored push was accepted when it was taught; it is kept as it is (ris forget removes it).
    if (options.stored) continue;
    const features::FeatureSchema& ranges = options.ranges ? *options.ranges : schema;
    const double lo = i < ranges.size() ? ranges[i].lo : 0.0;
    const double hi = i < ranges.size() ? ranges[i].hi : 1.0;
    const double span = hi - lo;
    if (std::abs((x - lo) / span) > kMaxNormalizedMagnitude) {
      throw InputError(fmt::format("feature {}{} is {}, beyond {:g} times the range {}..{} of the feature (from {:g} "
                                   "to {:g}); check its unit",
                                   i, name, x, kMaxNormalizedMagnitude, lo, hi, lo - kMaxNormalizedMagnitude * span,
                                   lo + kMaxNormalizedMagnitude * span));
    }
  }
  const std::size_t n = schema.size();
  if (empty) {
    if (n != 0 && len != n) {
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
  require_whole("push");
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
  require_whole("restore a push");
  check(push.words, push.features, options);
  if (!pushes_.empty() && push.id <= pushes_.back().id) {
    throw InputError(fmt::format("push id {} is not above the last id {}", push.id, pushes_.back().id));
  }
  if (push.id <= 0) throw InputError(fmt::format("push id {} is not positive", push.id));
  // The largest push id is 2^62, so that the next id after any push is still an int64.
  constexpr std::int64_t kMaxPushId = std::int64_t{1} << 62;
  if (push.id > kMaxPushId) throw InputError(fmt::format("push id {} is above the largest, {}", push.id, kMaxPushId));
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
    find_incomplete_words();  // every earlier push is now shorter than n
    renormalize();
  } else {
    const std::size_t n = schema_.normalized_size();
    normalized_.resize(pushes_.size() * n);
    schema_.normalize(pushes_.back().features, Eigen::Map<Eigen::VectorXd>(normalized_.data() + (pushes_.size() - 1) * n,
                                                                            static_cast<Eigen::Index>(n)));
    totals_.add(schema_, pushes_.back().features);
  }
  for (WordId w : incomplete_words_) ++words_[w].revision;
}

void SemanticPointCloud::find_incomplete_words() {
  incomplete_words_.clear();
  for (WordId w = 0; w < words_.size(); ++w) {
    bool old = false;
    for (std::uint32_t p : words_[w].points)
      old = old || static_cast<std::size_t>(pushes_[points_[p].push].features.size()) < schema_.size();
    if (old) incomplete_words_.push_back(w);
  }
}

void SemanticPointCloud::renormalize() {
  const std::size_t n = schema_.normalized_size();
  normalized_.assign(pushes_.size() * n, 0.0);
  totals_ = CloudTotals(schema_);
  for (std::size_t i = 0; i < pushes_.size(); ++i) {
    totals_.add(schema_, pushes_[i].features);
    if (static_cast<std::size_t>(pushes_[i].features.size()) != schema_.size()) continue;
    schema_.normalize(pushes_[i].features, Eigen::Map<Eigen::VectorXd>(normalized_.data() + i * n, static_cast<Eigen::Index>(n)));
  }
}

void SemanticPointCloud::set_schema(features::FeatureSchema schema) {
  require_whole("set the schema");
  if (!pushes_.empty() && schema.size() < dimension()) {
    throw InputError(fmt::format("schema has {} features but the Feature Space has dimension {}", schema.size(),
                                 dimension()));
  }
  const bool grows = !pushes_.empty() && schema.size() > dimension();
  schema_ = std::move(schema);
  if (grows) find_incomplete_words();
  renormalize();
  ++revision_;
  for (WordEntry& w : words_) ++w.revision;
}

WordId SemanticPointCloud::word_id(const std::string& word) const {
  const std::string w = canonical_word(word);
  auto it = word_index_.find(w);
  if (it != word_index_.end()) return it->second;
  throw_unknown_word(w, words());
}

void SemanticPointCloud::become_part_of(CloudTotals whole) {
  if (static_cast<std::size_t>(whole.count.size()) != schema_.size() ||
      static_cast<std::size_t>(whole.normalized_sum.size()) != schema_.normalized_size() || whole.pushes < pushes_.size()) {
    throw InputError(fmt::format("the totals of {} pushes over {} features cannot be those of a cloud holding {} of {} "
                                 "features",
                                 whole.pushes, whole.count.size(), pushes_.size(), schema_.size()));
  }
  totals_ = std::move(whole);
  partial_ = true;
  ++revision_;
  for (WordEntry& w : words_) ++w.revision;
}

void SemanticPointCloud::require_whole(const char* operation) const {
  if (partial_) {
    throw InputError(fmt::format("cannot {}: this cloud holds only the pushes of some words; change the store it "
                                 "came from",
                                 operation));
  }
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
  return grounding::nearest_words(word, words(), k);
}

std::vector<std::string> nearest_words(const std::string& word, const std::vector<std::string>& known, std::size_t k) {
  std::vector<std::pair<std::size_t, std::string>> scored;
  scored.reserve(known.size());
  for (const std::string& w : known) scored.emplace_back(edit_distance(word, w), w);
  const std::size_t keep = std::min(k, scored.size());
  std::partial_sort(scored.begin(), scored.begin() + static_cast<std::ptrdiff_t>(keep), scored.end());
  std::vector<std::string> out;
  for (std::size_t i = 0; i < keep; ++i) out.push_back(scored[i].second);
  return out;
}

void throw_unknown_word(const std::string& word, const std::vector<std::string>& known) {
  std::string message = "unknown word '" + printable(word, 64) + "'";
  if (known.empty()) {
    message += ": the dictionary is empty (nothing has been taught yet)";
  } else {
    const std::vector<std::string> near = nearest_words(word, known, 3);
    message += "; nearest known words: ";
    for (std::size_t i = 0; i < near.size(); ++i) message += (i ? ", " : "") + near[i];
  }
  throw UnknownWordError(word, message);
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

Eigen::VectorXd SemanticPointCloud::push_means(const std::vector<std::uint32_t>& pushes) const {
  const std::size_t n = dimension();
  Eigen::VectorXd sum = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(n));
  Eigen::VectorXd count = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(n));
  for (std::uint32_t i : pushes) {
    const Eigen::VectorXd& f = pushes_[i].features;
    sum.head(f.size()) += f;
    count.head(f.size()).array() += 1.0;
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
  Eigen::VectorXd means = push_means(word_pushes);
  const Eigen::VectorXd cloud = totals_.means();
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
  const Eigen::VectorXd means = totals_.means();
  Eigen::VectorXd z(n);
  for (std::size_t i = 0; i < pushes_.size(); ++i) {
    schema_.normalize(completed(i, means), z);
    out.row(static_cast<Eigen::Index>(i)) = z.transpose();
  }
  return out;
}

}  // namespace ris::grounding
