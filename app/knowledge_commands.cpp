// ris teach | words | import | export | schema: the Grounding Core's knowledge store.
#include <fmt/format.h>
#include <iostream>
#include <nlohmann/json.hpp>

#include "common.h"
#include "ris/core/error.h"
#include "ris/grounding/exchange.h"
#include "ris/vision/image_features.h"
#include "vision_options.h"

namespace ris::app {

namespace {

struct TeachArgs {
  StoreArgs store;
  std::vector<std::string> words;
  std::vector<double> features;
  std::string source = "cli";
  std::string image_path;
  bool allow_growth = false;
  std::string image;                       // teach from an image: ground the gazed object
  std::vector<std::string> feature_names;  // which image features a new store keeps
  VisionArgs vision;
};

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
  auto teach_args = std::make_shared<TeachArgs>();
  CLI::App* teach = app.add_subcommand("teach", "Ground words on an object's features: one push of the Semantic Point Cloud");
  add_db_option(*teach, teach_args->store);
  teach->add_option("words", teach_args->words, "Descriptive words, e.g. red large square")->required();
  teach->add_option("-f,--features", teach_args->features, "Feature values in schema order, comma separated")
      ->delimiter(',');
  teach->add_option("--image", teach_args->image,
                    "Measure the features on this image instead: the object at the centre of the gaze is grounded");
  teach->add_option("--feature-names", teach_args->feature_names,
                    "With --image into a new store: the image features to keep (default all 23), e.g. "
                    "centroid_x,centroid_y,h_mean")
      ->delimiter(',');
  teach->add_option("--source", teach_args->source, "Provenance: where the features came from")->capture_default_str();
  teach->add_option("--image-path", teach_args->image_path, "Provenance: the image the features were measured on");
  teach->add_flag("--allow-growth", teach_args->allow_growth, "Accept more features than the store's dimension");
  add_vision_options(*teach, teach_args->vision);
  teach->callback([teach_args] {
    const TeachArgs& a = *teach_args;
    if (a.image.empty() == a.features.empty())
      throw InputError("ris teach: give the features either with --features or with --image, exactly one of them");
    if (a.image.empty()) {
      const std::string flag = !a.feature_names.empty() ? "--feature-names" : first_image_option(a.vision);
      if (!flag.empty()) throw InputError("ris teach: " + flag + " needs --image");
    }
    // Perception first, so that an image without an object leaves no trace, not even an empty store.
    std::optional<vision::ImageSegmentation> seg;
    std::string method;
    if (!a.image.empty()) {
      vision::Frame frame;
      frame.bgr = vision::read_image(a.image);
      frame.source = a.image;
      load_geometry(a.vision).apply(frame);
      const vision::SegmentationParams params = segmentation_params(a.vision);
      method = vision::to_string(params.method);
      seg = vision::ImageSegmenter(params).segment(frame);
      if (!seg->gaze)
        throw InputError(fmt::format("ris teach: no object found in '{}' with the {} method; nothing was taught",
                                     a.image, method));
    }
    grounding::Store store(a.store.db);
    Eigen::VectorXd f;
    grounding::Provenance provenance{a.source, "", a.image_path};
    if (seg) {
      // Keep the store's image features of the object at the centre of the gaze.
      const vision::ImageObject& obj = seg->objects[*seg->gaze];
      const grounding::FeatureSchema full = vision::image_feature_schema(seg->width, seg->height);
      const grounding::FeatureSchema& stored = store.cloud().schema();
      std::vector<std::string> names = image_feature_subset(stored);
      if (stored.empty()) {
        if (!a.feature_names.empty()) names = a.feature_names;
        store.set_schema(vision::select_schema(full, names));
      } else if (!a.feature_names.empty() && a.feature_names != names) {
        std::string kept;
        for (const auto& n : names) kept += (kept.empty() ? "" : ",") + n;
        throw InputError("ris teach: --feature-names differs from the store's schema (" + kept +
                         "); a store keeps one schema");
      }
      // The pixel ranges of the schema come from the image size it was declared with.
      for (const auto& [name, extent] : {std::pair{"centroid_x", seg->width}, std::pair{"centroid_y", seg->height}}) {
        const auto i = store.cloud().schema().index_of(name);
        if (i && store.cloud().schema()[*i].hi != extent)
          std::cerr << fmt::format("warning: '{}' is {} px along {}, the store's schema was declared for {} px; "
                                   "pixel features of different image sizes are not comparable\n",
                                   a.image, extent, name, store.cloud().schema()[*i].hi);
      }
      f = vision::select_features(full, obj.features, names);
      provenance.source = a.source == "cli" ? "vision:" + method : a.source;
      provenance.image_path = a.image_path.empty() ? a.image : a.image_path;
      std::cout << fmt::format("object #{} of {} at the centre of the gaze, pixel ({:.1f}, {:.1f}){}\n", *seg->gaze,
                               seg->objects.size(), obj.pixel.x(), obj.pixel.y(),
                               obj.touches_border ? "; it touches the image border, so it may be cut off" : "");
    } else {
      f = Eigen::Map<const Eigen::VectorXd>(a.features.data(), static_cast<Eigen::Index>(a.features.size()));
    }
    const std::int64_t id = store.push(a.words, f, provenance, {a.allow_growth});
    std::cout << fmt::format("push {}: {} point(s) in a {}-dimensional Feature Space ({})\n", id, a.words.size(),
                             store.cloud().dimension(), store.path().string());
  });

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
    const grounding::FeatureSchema s = grounding::FeatureSchema::from_json(read_json_file(schema_args->file));
    grounding::Store store(schema_args->store.db);
    store.set_schema(s);
    std::cout << fmt::format("schema of {} feature(s) declared in {}\n", s.size(), store.path().string());
  });
}

}  // namespace ris::app
