// ris words | import | export | schema: the Grounding Core's knowledge store.
#include <fmt/format.h>
#include <iostream>
#include <nlohmann/json.hpp>

#include "common.h"
#include "ris/core/config.h"
#include "ris/core/error.h"
#include "ris/grounding/exchange.h"

namespace ris::app {

namespace {

struct ListArgs {
  StoreArgs store;
  bool json = false;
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
    const auto dict = store.cloud().dictionary();
    if (words_args->json) {
      nlohmann::json j = nlohmann::json::object();
      for (const auto& [w, n] : dict) j[w] = n;
      std::cout << nlohmann::json{{"dimension", store.cloud().dimension()}, {"pushes", store.cloud().pushes().size()},
                                  {"words", j}}
                       .dump(2)
                << "\n";
      return;
    }
    if (dict.empty()) {
      std::cout << "The dictionary is empty: nothing has been taught yet.\n";
      return;
    }
    std::cout << fmt::format("{} words, {} pushes, dimension {}\n", dict.size(), store.cloud().pushes().size(),
                             store.cloud().dimension());
    for (const auto& [w, n] : dict) std::cout << fmt::format("  {:<20} {}\n", w, n);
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
      std::cout << store.cloud().schema().to_json().dump(2) << "\n";
      return;
    }
    const features::FeatureSchema s = features::FeatureSchema::from_json(config::read_json_file(schema_args->file));
    grounding::Store store(schema_args->store.db);
    store.set_schema(s);
    std::cout << fmt::format("schema of {} feature(s) declared in {}\n", s.size(), store.path().string());
  });
}

}  // namespace ris::app
