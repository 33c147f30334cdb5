// The Semantic Point Cloud S of thesis 4.2.3: the robot's grounded vocabulary.
//
// A push of (words w, features f) adds one labelled point per word, all at the coordinates f (thesis 4.2.4).
// Each point s has
//   R_F(s): its features (the push's feature vector, raw units of the schema, see feature_schema.h),
//   R_D(s): its word (an entry of the dictionary D),
//   R_A(s): its accompanying words, the other words of the same push (thesis 5.1.2, Eq. 5.17).
// The points sharing a word form that word's Semantic Subspace.
//
// Feature Space dimension n: 0 until the first push, which sets it. A later push of another length is
// rejected with an error naming both lengths, unless PushOptions::allow_growth is set and the push is
// longer. Growth semantics: n becomes the new length and the schema gains identity entries for the new
// features; old points keep the features they were measured with and their missing trailing features are
// imputed, whenever a word's points are read (normalized_points()), with the mean of that feature over the
// word's points that have it, or, when none has, over every push that has it.
#pragma once

#include <Eigen/Core>
#include <cassert>
#include <cstdint>
#include <string>
#include <unordered_map>
#include <vector>

#include "ris/features/feature_schema.h"

namespace ris::grounding {

/// Where a push came from.
struct Provenance {
  std::string source;      ///< Free text: "cli", "spatial-experiment", "camera:0", ...
  std::string time_utc;    ///< ISO 8601 UTC time of the push; filled in with the current time when empty.
  std::string image_path;  ///< Optional path of the image the features were measured on.
};

/// One push: the unit of teaching, and of persistence (one transaction per push in the store).
struct Push {
  std::int64_t id = 0;            ///< Positive, increasing in push order.
  std::vector<std::string> words; ///< Descriptive words, in the order they were given (lower case).
  Eigen::VectorXd features;       ///< Raw features; length = the dimension n at the time of the push.
  Provenance provenance;
};

struct PushOptions {
  bool allow_growth = false;  ///< Accept a push longer than the current dimension n (see the file comment).
  /// The push was read back from a store: its words were canonical when it was taught, under the rules of that
  /// time, so only emptiness is checked (a store written before UTF-8 was checked strictly still opens).
  bool stored = false;
  /// Check the features' ranges against this schema instead of the cloud's: an import that declares its schema
  /// after its pushes (a grown cloud's first pushes are shorter than it).
  const features::FeatureSchema* ranges = nullptr;
};

/// Cloud-wide sums over every push, for what a prediction needs beyond its words' own points: the means that
/// impute features missing after growth, and the spread of everything seen (the predictors' prior). A cloud
/// keeps them in step with its pushes; a store keeps the same sums on disk, so that a cloud of only some words'
/// pushes (Store::cloud_of) predicts exactly as the whole cloud would.
struct CloudTotals {
  std::size_t pushes = 0;
  Eigen::VectorXd count;              ///< Per raw feature: the pushes that have it (one before growth lacks later ones).
  Eigen::VectorXd sum;                ///< Per raw feature: the sum of its raw values over those pushes.
  Eigen::VectorXd normalized_sum;     ///< Per normalized dimension: the sum over the pushes that have its feature.
  Eigen::VectorXd normalized_sum_sq;  ///< The same for the squares.

  /// Empty sums sized for `schema`.
  explicit CloudTotals(const features::FeatureSchema& schema = {});
  /// Adds one push (raw features, at most schema.size() of them).
  void add(const features::FeatureSchema& schema, const Eigen::Ref<const Eigen::VectorXd>& raw);
  /// Per raw feature, the mean over the pushes that have it; 0 where none has.
  Eigen::VectorXd means() const;
  /// Per normalized dimension, the population variance over every push, a missing feature counting as the
  /// mean of those who have it (as normalized_pushes() imputes it).
  Eigen::VectorXd normalized_variance(const features::FeatureSchema& schema) const;
  /// Little-endian float64 bytes, as the store keeps them; decode() checks the sizes against `schema`.
  std::string encode() const;
  static CloudTotals decode(const std::string& bytes, const features::FeatureSchema& schema);
};

/// Index of a word in the dictionary: dense, in order of first appearance.
using WordId = std::uint32_t;

/// One labelled point of S.
struct SemanticPoint {
  std::uint32_t push;  ///< Index into pushes() (not the push id).
  WordId word;         ///< R_D.
};

class SemanticPointCloud {
 public:
  /// An empty cloud. With an empty schema, the first push defines an identity schema of its length.
  explicit SemanticPointCloud(features::FeatureSchema schema = {});

  /// Throws InputError if (words, features) cannot be pushed: no words, a word that is empty or contains
  /// whitespace or control characters, a non-finite feature (naming its index and name), a length that
  /// differs from the dimension n (naming both), or a schema length mismatch.
  void check(const std::vector<std::string>& words, const Eigen::Ref<const Eigen::VectorXd>& features,
             const PushOptions& options = {}) const {
    check_push(schema_, pushes_.empty(), words, features, options);
  }
  /// The same check against a cloud of this schema, empty or not (what a store checks without loading pushes).
  /// Also refuses a feature farther than kMaxNormalizedMagnitude normalized units from the schema's range
  /// (x < lo − k·(hi − lo) or x > lo + k·(hi − lo)), naming it: such a value is a unit or sensor error, and its
  /// square would overflow the predictors' sums.
  static void check_push(const features::FeatureSchema& schema, bool empty, const std::vector<std::string>& words,
                         const Eigen::Ref<const Eigen::VectorXd>& features, const PushOptions& options = {});
  /// How far outside its range a feature may be, in multiples of hi − lo (of 0..1 for an undeclared feature).
  static constexpr double kMaxNormalizedMagnitude = 1e9;

  /// Adds one point per word (thesis 4.2.4). Words are lower-cased. Returns the new push id.
  std::int64_t push(const std::vector<std::string>& words, const Eigen::Ref<const Eigen::VectorXd>& features,
                    Provenance provenance = {}, const PushOptions& options = {});

  /// Re-adds a push read back from a store, keeping its id (which must exceed every id so far).
  void restore(Push push, const PushOptions& options = {});

  /// Makes this cloud the pushes of some words of a larger cloud whose totals are `whole` (see CloudTotals):
  /// its predictions are then those of the whole cloud for queries of those words. Such a part cannot be
  /// changed (push, restore and set_schema throw InputError); push into the store it came from.
  void become_part_of(CloudTotals whole);
  /// True for a part made by become_part_of().
  bool partial() const { return partial_; }
  /// The cloud-wide sums: this cloud's own, or the whole's for a part.
  const CloudTotals& totals() const { return totals_; }

  /// Dimension n of the Feature Space; 0 before the first push.
  std::size_t dimension() const { return schema_.size(); }
  const features::FeatureSchema& schema() const { return schema_; }
  /// Replaces the schema; its length must equal dimension() unless the cloud is empty, or exceed it (which grows
  /// the Feature Space, as a longer push with allow_growth would).
  void set_schema(features::FeatureSchema schema);

  const std::vector<Push>& pushes() const { return pushes_; }
  const std::vector<SemanticPoint>& points() const { return points_; }
  bool empty() const { return pushes_.empty(); }

  // The dictionary D.
  std::size_t word_count() const { return words_.size(); }
  const std::string& word(WordId id) const { return entry(id).text; }
  /// The id of `word` (lower-cased), or throws UnknownWordError suggesting the nearest known words.
  WordId word_id(const std::string& word) const;
  bool contains(const std::string& word) const;
  /// Words sorted alphabetically with their point counts.
  std::vector<std::pair<std::string, std::size_t>> dictionary() const;
  /// The words alone, sorted.
  std::vector<std::string> words() const;
  /// Up to k known words nearest to `word` by edit distance, nearest first.
  std::vector<std::string> nearest_words(const std::string& word, std::size_t k = 3) const;

  /// The Semantic Subspace of a word: indices into points().
  const std::vector<std::uint32_t>& points_of(WordId id) const { return entry(id).points; }
  /// Increases every time a push adds a point to the word (for caches of per-word models).
  std::uint64_t revision(WordId id) const { return entry(id).revision; }
  /// Increases on every change of the cloud (push, restore, schema).
  std::uint64_t revision() const { return revision_; }
  /// Unique per cloud object in this process, and renewed when a cloud is copied or assigned, so that caches
  /// keyed by (instance, revision) never confuse two clouds.
  std::uint64_t instance() const { return instance_.value; }

  /// R_F of a point in raw units, with missing features (after growth) imputed.
  Eigen::VectorXd features(std::uint32_t point) const;
  /// R_A of a point: the word ids of the other words of its push (a duplicate word counts once per
  /// other occurrence).
  std::vector<WordId> accompanying(std::uint32_t point) const;
  /// How many times word `w` is in the point's R_A (without allocating it).
  std::size_t accompanying_count(std::uint32_t point, WordId w) const;
  /// Word ids of a push, aligned with its words.
  const std::vector<WordId>& push_word_ids(std::uint32_t push) const {
    assert(push < push_word_ids_.size());
    return push_word_ids_[push];
  }

  /// The normalized coordinates of a word's points, one row per point, in points_of() order, with
  /// missing features imputed (see the file comment).
  Eigen::MatrixXd normalized_points(WordId id) const;
  /// Normalized coordinates of every push (one row per push), imputed the same way with cloud means.
  Eigen::MatrixXd normalized_pushes() const;
  /// Per normalized dimension, the variance of normalized_pushes() (from totals(), so also for a part).
  Eigen::VectorXd normalized_variance() const { return totals_.normalized_variance(schema_); }

  /// The longest word a cloud keeps [bytes of UTF-8].
  static constexpr std::size_t kMaxWordBytes = 256;
  /// Lower-cases a word's ASCII letters; throws InputError if it is empty, longer than kMaxWordBytes, not
  /// well-formed UTF-8 (strictly: no overlong forms, surrogates or code points above U+10FFFF; no normalization,
  /// so "é" as one code point and as e + U+0301 are two words), or holds whitespace or control characters.
  static std::string canonical_word(const std::string& word);

 private:
  struct WordEntry {
    std::string text;
    std::vector<std::uint32_t> points;
    std::uint64_t revision = 0;
  };
  // Ids come from word_id() (which throws for an unknown word): a bad one is a bug of the caller.
  const WordEntry& entry(WordId id) const {
    assert(id < words_.size());
    return words_[id];
  }
  void append(Push push, const PushOptions& options);
  // Raw features of push `i` with trailing features imputed by `means` (length dimension()).
  Eigen::VectorXd completed(std::size_t i, const Eigen::VectorXd& fallback_means) const;
  Eigen::VectorXd push_means(const std::vector<std::uint32_t>& pushes) const;
  // Per feature, the value missing features of word `w`'s points are imputed with (see the file comment).
  Eigen::VectorXd imputation_means(WordId w) const;

  void require_whole(const char* operation) const;
  // The words with a point measured before the last growth (see incomplete_words_).
  void find_incomplete_words();
  // Normalized coordinates of every push with all n features, row-major with stride N (stale rows of
  // shorter, grown pushes are never read). Kept in step with pushes_ and the schema.
  void renormalize();
  features::FeatureSchema schema_;
  std::vector<double> normalized_;
  std::vector<Push> pushes_;
  std::vector<std::vector<WordId>> push_word_ids_;
  std::vector<SemanticPoint> points_;
  std::vector<WordEntry> words_;
  std::unordered_map<std::string, WordId> word_index_;
  std::uint64_t revision_ = 0;
  // Words with points measured before a growth: their imputed features depend on later pushes of any word,
  // so every push bumps their revision.
  std::vector<WordId> incomplete_words_;
  CloudTotals totals_;
  bool partial_ = false;
  struct InstanceId {
    static std::uint64_t next();
    std::uint64_t value = next();
    InstanceId() = default;
    InstanceId(const InstanceId&) : value(next()) {}
    InstanceId& operator=(const InstanceId&) {
      value = next();
      return *this;
    }
  };
  InstanceId instance_;
};

/// Up to k of `known` nearest to `word` by edit distance, nearest first (ties alphabetically).
std::vector<std::string> nearest_words(const std::string& word, const std::vector<std::string>& known, std::size_t k = 3);
/// Throws UnknownWordError for `word` (canonical), suggesting the nearest of `known` (or saying the dictionary
/// is empty).
[[noreturn]] void throw_unknown_word(const std::string& word, const std::vector<std::string>& known);

/// Current UTC time as ISO 8601 with milliseconds, e.g. "2026-12-13T07:34:14.123Z".
std::string utc_now();

}  // namespace ris::grounding
