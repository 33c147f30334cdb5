// Speech in: PocketSphinx (0.8, the en-us acoustic model) constrained by a JSGF grammar. Audio is checked
// (silence, clipping, rate, length: rejection statuses, never a guess), resampled to 16 kHz, decoded; a
// decoding that matches nothing in the grammar is rejected too.
#pragma once

#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "ris/core/config.h"
#include "ris/speech/audio.h"
#include "ris/speech/denoise.h"

namespace ris::speech {

struct RecognizerParams {
  std::string model_dir = "/usr/share/pocketsphinx/model/en-us/en-us";           ///< Acoustic model.
  std::string dictionary = "/usr/share/pocketsphinx/model/en-us/cmudict-en-us.dict";  ///< Pronunciations.
  AudioCheckParams audio;
  int dither_seed = 1;  ///< Seeds the dither (noise PocketSphinx adds to the samples), so recognition is repeatable.
  /// The decoder's weights (PocketSphinx's -lw, -wip, -silprob, -fillprob; its defaults): the grammar's weight
  /// against the acoustics, a word's insertion penalty (a probability: lower inserts fewer words), and the
  /// probabilities of a silence and of a filler (breath, noise) between words.
  double language_weight = 6.5;
  double word_insertion_penalty = 0.65;
  double silence_probability = 0.005;
  double filler_probability = 1e-8;
  bool remove_noise = true;  ///< PocketSphinx's spectral noise removal (-remove_noise).
  DenoiseParams denoise;      ///< ris' speech enhancement before PocketSphinx (speech/denoise.h).
  /// Vocal tract length normalization: the frequency axis warped by this factor (-warp_type inverse_linear);
  /// 1 leaves it.
  double vtln_warp = 1.0;
  /// Acoustic adaptation: an MLLR transform of the model's means (sphinxtrain's mllr_solve format, PocketSphinx's
  /// -mllr); empty for none. A model folder from `ris enroll --method mllr` holds its own (`mllr_matrix`), applied
  /// without this.
  std::string mllr;
  /// Rejection by a garbage model: beside the grammar's public rule, the decoder may take any string of phones,
  /// each costing this probability (scaled by the language weight like the grammar's own); audio the phones fit
  /// better than any command is rejected (out_of_grammar). Higher rejects more; 0 turns it off.
  double garbage_probability = 0.0;
  /// Rejection by disagreement: each utterance is also decoded by two other front ends, at once in threads of
  /// their own (ris' enhancement switched the other way; PocketSphinx's noise removal switched the other way), and
  /// it is rejected (unsure) unless all three hear the same words. Noise makes the front ends err differently,
  /// while clean speech they hear alike. Off by default: it takes two more decoders.
  bool cross_check = false;
  /// Rejection of background speech: when the sentence's last word (its level: its loudest frame's RMS) is this
  /// many dB or more below the loudest word's, it is taken for another talker's (babble, a radio) heard on after
  /// the command, and the utterance is rejected (unsure). 0 turns it off.
  double background_db = 0.0;
  /// The last word counts only when it is this long [s]: a short one ("a", the end of a word) can be far quieter
  /// than the stressed words before it.
  double background_min_seconds = 0.12;
  /// The search's pruning (PocketSphinx's -beam, -wbeam, -maxhmmpf, -topn; its defaults): hypotheses below `beam`
  /// times the best are dropped, words ending below `word_beam` times the best; at most `max_hmms_per_frame` HMMs
  /// are kept a frame (-1: no limit); the `top_n` best Gaussians of each codebook are scored. Tighter is faster.
  double beam = 1e-48;
  double word_beam = 7e-29;
  int max_hmms_per_frame = 30000;
  int top_n = 4;
  /// Throws InputError naming a weight out of its range.
  void validate() const;

  template <class V>
  void fields(V& v) {
    v("model_dir", model_dir)("dictionary", dictionary)("audio", audio)("dither_seed", dither_seed)(
        "language_weight", language_weight)("word_insertion_penalty", word_insertion_penalty)(
        "silence_probability", silence_probability)("filler_probability", filler_probability)("remove_noise", remove_noise)(
        "vtln_warp", vtln_warp)("mllr", mllr)("beam", beam)("word_beam", word_beam)("max_hmms_per_frame", max_hmms_per_frame)("top_n", top_n)("garbage_probability", garbage_probability)("cross_check", cross_check)(
        "background_db", background_db)("background_min_seconds", background_min_seconds)("denoise", denoise);
  }
  nlohmann::json to_json() const { return config::to_json(*this); }
  static RecognizerParams from_json(const nlohmann::json& j, const std::string& path = "recognizer") {
    return config::from_json<RecognizerParams>(j, path);
  }
};

enum class RecognitionStatus {
  recognized,
  rejected_audio,   ///< The audio check failed (see `audio`).
  no_match,         ///< The decoder found nothing in the grammar (noise, speech out of the grammar).
  out_of_grammar,   ///< The garbage model fit the audio better than any command (RecognizerParams::garbage_probability).
  unsure,           ///< The front ends heard different words (RecognizerParams::cross_check), or a word was as
                    ///< quiet as background speech (RecognizerParams::background_db).
};
std::string to_string(RecognitionStatus s);

struct Recognition {
  RecognitionStatus status = RecognitionStatus::no_match;
  std::string text;          ///< The words heard (recognized only).
  /// The next best sentences after `text`, best first, each different (when asked for: recognize's
  /// `alternatives`).
  std::vector<std::string> alternatives;
  AudioCheck audio;
  double audio_seconds = 0.0;
  double decode_seconds = 0.0;  ///< Wall time of decoding [s].
  double real_time_factor() const { return audio_seconds > 0 ? decode_seconds / audio_seconds : 0.0; }
  std::string message;       ///< Why, when not recognized.
  /// With RecognizerParams::cross_check: what the other front ends heard (their text, empty when they heard no
  /// command), in the order the parameter lists them.
  std::vector<std::string> checks;
  /// Each word's level [dB] against the loudest word's (0 for the loudest, negative for the others), in the
  /// order of `text` (recognized, or unsure for a quiet word).
  std::vector<double> word_levels_db;
  std::vector<double> word_seconds;  ///< Each word's duration [s], in the same order.
};

class Recognizer {
 public:
  /// Throws InputError naming the model or dictionary when PocketSphinx cannot load them.
  explicit Recognizer(RecognizerParams params = {});
  ~Recognizer();
  Recognizer(const Recognizer&) = delete;
  Recognizer& operator=(const Recognizer&) = delete;

  /// Uses `jsgf` from now on. Every word must have a pronunciation (has_word / add_word first); throws
  /// InputError naming the words that have none.
  /// `word_probability` weighs words (a probability each, in (0, 1]): every transition by such a word costs it,
  /// scaled by the language weight as a language model's probability is (a phone loop's cost per phone, a new
  /// word's prior).
  void set_grammar(const std::string& jsgf, const std::vector<std::string>& words,
                   const std::map<std::string, double>& word_probability = {});
  bool has_word(const std::string& word) const;
  /// Adds a pronunciation in the model's phones (e.g. "T AH CH"); throws InputError when PocketSphinx refuses it.
  void add_word(const std::string& word, const std::string& phones);
  /// Many at once (the decoder is rebuilt once): (word, phones) pairs.
  void add_words(const std::vector<std::pair<std::string, std::string>>& words);
  /// The dictionary's pronunciation of `word` (its first), or nullopt.
  std::optional<std::string> pronunciation(const std::string& word) const;
  /// The garbage model's words, one a phone ("garbage_aa"...): a hypothesis holding one is out of the grammar.
  static bool garbage_word(const std::string& word);
  /// A pronunciation for a word the dictionary lacks, derived from espeak-ng's phonemes mapped to the model's
  /// phones; nullopt when a phoneme has no counterpart.
  static std::optional<std::string> pronounce(const std::string& word);

  /// Decodes `audio` by the grammar; with `alternatives` > 0, also up to that many next best sentences.
  Recognition recognize(const Audio& audio, int alternatives = 0);
  /// The next best sentences (up to `n`, best first, each different and none the garbage's) of the last utterance
  /// recognize() recognized; none after one it did not. Any grammar change since loses them too.
  std::vector<std::string> next_best(int n);

 private:
  // A decoder of the cross-check: it dithers the samples itself, since PocketSphinx's dither draws from one random
  // generator for the whole process, which decoders in several threads must not share.
  Recognizer(RecognizerParams params, bool own_dither);
  // Adds checked pronunciations to this decoder only (not to the cross-check's).
  void add_own_words(const std::vector<std::pair<std::string, std::string>>& words);
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace ris::speech
