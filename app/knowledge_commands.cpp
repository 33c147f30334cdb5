// ris words | import | export | schema: the Grounding Core's knowledge store.
#include <fmt/format.h>
#include <iostream>
#include <nlohmann/json.hpp>

#include "common.h"
#include "ris/core/config.h"
#include "ris/core/error.h"
#include "ris/core/text.h"
#include "ris/grounding/exchange.h"

namespace ris::app {

namespace {

struct ListArgs {
  StoreArgs store;
  bool json = false;
};

struct ForgetArgs {
  StoreArgs store;
  std::vector<std::int64_t> pushes;
  std::string word;
  std::string reason;
  std::string by = "cli";
  bool list = false;
};

struct FileArgs {
  StoreArgs store;
  std::string file;
  bool allow_growth = false;
};

}  // namespace

void register_knowledge_commands(CLI::App& app) {
  auto words_args = std::make_shared<ListArgs>();
  CLI::App* words = app.add_subcommand("words", "The dictionary: every word taught, with its number of points");
  add_db_option(*words, words_args->store);
  words->add_flag("--json", words_args->json, "Print JSON");
  words->callback([words_args] {
    grounding::Store store(words_args->store.db, {.create_if_missing = false, .read_only = true});
    const auto dict = store.dictionary();
    // A word taught before words were checked strictly may not be UTF-8: it is shown escaped, as ris forget
    // --word takes it.
    if (words_args->json) {
      nlohmann::json j = nlohmann::json::object();
      for (const auto& [w, n] : dict) j[valid_utf8(w) ? w : printable(w, SIZE_MAX)] = n;
      std::cout << nlohmann::json{{"dimension", store.dimension()}, {"pushes", store.push_count()}, {"words", j}}.dump(2)
                << "\n";
      return;
    }
    if (dict.empty()) {
      std::cout << "The dictionary is empty: nothing has been taught yet.\n";
      return;
    }
    std::cout << fmt::format("{} words, {} pushes, dimension {}\n", dict.size(), store.push_count(), store.dimension());
    for (const auto& [w, n] : dict) std::cout << fmt::format("  {:<20} {}\n", printable(w, SIZE_MAX), n);
  });

  auto import_args = std::make_shared<FileArgs>();
  CLI::App* import = app.add_subcommand("import", "Append the pushes of a JSON or CSV export to the store");
  add_db_option(*import, import_args->store);
  import->add_option("file", import_args->file, "A .json or .csv file")->required();
  import->add_flag("--allow-growth", import_args->allow_growth, "Accept pushes longer than the store's dimension");
  import->callback([import_args] {
    const grounding::SemanticPointCloud cloud = grounding::import_file(import_args->file, {import_args->allow_growth});
    grounding::Store store(import_args->store.db);
    const std::size_t n = store.append(cloud, {import_args->allow_growth});
    std::cout << fmt::format("imported {} push(es) into {}\n", n, store.path().string());
  });

  auto export_args = std::make_shared<FileArgs>();
  CLI::App* exp = app.add_subcommand("export", "Write the store as JSON or CSV (by the file's extension)");
  add_db_option(*exp, export_args->store);
  exp->add_option("file", export_args->file, "A .json or .csv file")->required();
  exp->callback([export_args] {
    grounding::Store store(export_args->store.db, {.create_if_missing = false, .read_only = true});
    grounding::export_file(store.cloud(), export_args->file);
    std::cout << fmt::format("exported {} push(es) to {}\n", store.cloud().pushes().size(), export_args->file);
  });

  auto schema_args = std::make_shared<FileArgs>();
  CLI::App* schema = app.add_subcommand("schema", "Show the feature schema, or declare it from a JSON file");
  add_db_option(*schema, schema_args->store);
  schema->add_option("file", schema_args->file,
                     "JSON array of {\"name\", \"unit\", \"lo\", \"hi\", \"periodic\"} to declare; omit to show");
  schema->callback([schema_args] {
    if (schema_args->file.empty()) {
      grounding::Store store(schema_args->store.db, {.create_if_missing = false, .read_only = true});
      std::cout << store.schema().to_json().dump(2) << "\n";
      return;
    }
    const features::FeatureSchema s = features::FeatureSchema::from_json(config::read_json_file(schema_args->file));
    grounding::Store store(schema_args->store.db);
    store.set_schema(s);
    std::cout << fmt::format("schema of {} feature(s) declared in {}\n", s.size(), store.path().string());
  });

  auto forget_args = std::make_shared<ForgetArgs>();
  CLI::App* forget = app.add_subcommand(
      "forget", "Forget pushes (--push) or a word (--word), keeping a record of what, when, by whom and why");
  add_db_option(*forget, forget_args->store);
  forget->add_option("--push", forget_args->pushes, "Ids of pushes to forget (ris export shows them)");
  forget->add_option("--word", forget_args->word,
                     "A word to remove from every push; pushes left without words are forgotten. A word that is not "
                     "UTF-8 is given as ris words shows it (\\xNN)");
  forget->add_option("--reason", forget_args->reason, "Why, for the record");
  forget->add_option("--by", forget_args->by, "Who, for the record")->capture_default_str();
  forget->add_flag("--list", forget_args->list, "List what was forgotten");
  forget->callback([forget_args] {
    const ForgetArgs& a = *forget_args;
    const int given = (a.pushes.empty() ? 0 : 1) + (a.word.empty() ? 0 : 1) + (a.list ? 1 : 0);
    if (given != 1) throw InputError("ris forget: give exactly one of --push, --word or --list");
    if (a.list) {
      grounding::Store store(a.store.db, {.create_if_missing = false, .read_only = true});
      const auto records = store.forgotten();
      if (records.empty()) std::cout << "Nothing has been forgotten.\n";
      for (const auto& r : records) {
        std::cout << fmt::format("{} push {} ({}, {} from {}){}; by {}{}\n", r.forgotten_utc, r.push_id, r.words,
                                 r.pushed_utc, r.push_source, r.word.empty() ? "" : ": the word '" + r.word + "'",
                                 r.forgotten_by, r.reason.empty() ? "" : ", because " + r.reason);
      }
      return;
    }
    grounding::Store store(a.store.db, {.create_if_missing = false});
    std::size_t changed = 0;
    if (!a.word.empty()) {
      changed = store.forget_word(a.word, a.by, a.reason);
      std::cout << fmt::format("forgot the word '{}' in {} push(es) of {}\n", printable(a.word), changed,
                               store.path().string());
      return;
    }
    for (std::int64_t id : a.pushes) changed += store.forget_push(id, a.by, a.reason);
    std::cout << fmt::format("forgot {} push(es) of {}; {} remain\n", changed, store.path().string(), store.push_count());
  });

  auto check_args = std::make_shared<ListArgs>();
  CLI::App* check = app.add_subcommand(
      "check", "Check the whole store: SQLite's integrity check, every push's checksum, the counts and totals");
  add_db_option(*check, check_args->store);
  check->callback([check_args] {
    grounding::Store store(check_args->store.db, {.create_if_missing = false, .read_only = true});
    const std::vector<std::string> problems = store.verify();
    if (problems.empty()) {
      std::cout << fmt::format("{}: sound ({} pushes, {} words)\n", store.path().string(), store.push_count(),
                               store.dictionary().size());
      return;
    }
    std::string list;
    for (const std::string& p : problems) list += "\n  " + p;
    throw StoreError(fmt::format("store '{}' has {} problem(s):{}", store.path().string(), problems.size(), list));
  });
}

}  // namespace ris::app
