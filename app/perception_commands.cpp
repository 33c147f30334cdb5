// ris teach | recognize: grounding words on what is measured (given features or the object at the centre of an
// image's gaze), and ranking a scene's objects (given or segmented in an image) by how well they fit words.
#include <fmt/format.h>
#include <iostream>
#include <nlohmann/json.hpp>

#include "common.h"
#include "perception_commands.h"
#include "ris/core/error.h"
#include "ris/grounding/store.h"
#include "ris/inference/recognition.h"
#include "ris/inference/scene_io.h"
#include "ris/vision/image_features.h"
#include "ris/vision/overlay.h"
#include "vision_options.h"

namespace ris::app {

namespace {

struct TeachArgs {
  StoreArgs store;
  std::vector<std::string> words;
  std::string features_text;  // -f, parsed strictly
  std::string source = "cli";
  std::string image_path;
  bool allow_growth = false;
  std::string image;                       // teach from an image: ground the gazed object
  std::vector<std::string> feature_names;  // which image features a new store keeps
  VisionArgs vision;
};

struct RecognizeCmd {
  StoreArgs store;
  PredictArgs predict;
  std::vector<std::string> words;
  std::string scene;
  std::string image;
  std::string overlay;
  VisionArgs vision;
  std::string metric = "predictor";
  bool json = false;
};

}  // namespace

void register_perception_commands(CLI::App& app) {
  auto teach_args = std::make_shared<TeachArgs>();
  CLI::App* teach = app.add_subcommand("teach", "Ground words on an object's features: one push of the Semantic Point Cloud");
  add_db_option(*teach, teach_args->store);
  teach->add_option("words", teach_args->words, "Descriptive words, e.g. red large square")->required();
  teach->add_option("-f,--features", teach_args->features_text, "Feature values in schema order, comma separated");
  teach->add_option("--image", teach_args->image,
                    "Measure the features on this image instead: the object at the centre of the gaze is grounded");
  teach->add_option("--feature-names", teach_args->feature_names,
                    "With --image into a new store: the image features to keep (default all 24), e.g. "
                    "centroid_x,centroid_y,h_mean")
      ->delimiter(',');
  teach->add_option("--source", teach_args->source, "Provenance: where the features came from")->capture_default_str();
  teach->add_option("--image-path", teach_args->image_path, "Provenance: the image the features were measured on");
  teach->add_flag("--allow-growth", teach_args->allow_growth, "Accept more features than the store's dimension");
  add_vision_options(*teach, teach_args->vision);
  teach->callback([teach_args] {
    const TeachArgs& a = *teach_args;
    const std::vector<double> values = a.features_text.empty() ? std::vector<double>{}
                                                              : parse_number_list(a.features_text, "--features");
    if (a.image.empty() == values.empty())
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
      // Keep the store's image features of the object at the centre of the gaze (all 24 or --feature-names for
      // a new store), at this image's size.
      const vision::ImageObject& obj = seg->objects[*seg->gaze];
      const vision::StoredImageFeatures stored =
          vision::stored_image_features(store.schema(), seg->width, seg->height, a.feature_names);
      store.ensure_schema(stored.schema);
      f = stored.values(obj.features);
      provenance.source = a.source == "cli" ? "vision:" + method : a.source;
      provenance.image_path = a.image_path.empty() ? a.image : a.image_path;
      std::cout << fmt::format("object #{} of {} at the centre of the gaze, pixel ({:.1f}, {:.1f}){}\n", *seg->gaze,
                               seg->objects.size(), obj.pixel.x(), obj.pixel.y(),
                               obj.touches_border ? "; it touches the image border, so it may be cut off" : "");
    } else {
      f = Eigen::Map<const Eigen::VectorXd>(values.data(), static_cast<Eigen::Index>(values.size()));
    }
    const std::int64_t id = store.push(a.words, f, provenance, {a.allow_growth});
    std::cout << fmt::format("push {}: {} point(s) in a {}-dimensional Feature Space ({})\n", id, a.words.size(),
                             store.dimension(), store.path().string());
  });

  auto ra = std::make_shared<RecognizeCmd>();
  CLI::App* recognize = app.add_subcommand("recognize", "Rank a scene's objects by how well they fit the words (I_2A)");
  add_db_option(*recognize, ra->store);
  add_predict_options(*recognize, ra->predict);
  recognize->add_option("--scene", ra->scene, "Scene objects: JSON or CSV (label, features..., [x, y, z])");
  recognize->add_option("--image", ra->image, "Or: segment this image and rank its objects");
  recognize->add_option("--overlay", ra->overlay, "With --image: write an overlay PNG with the winner marked");
  add_vision_options(*recognize, ra->vision);
  recognize->add_option("--metric", ra->metric, "predictor (the predictor's own metric) or euclidean (the thesis')")
      ->capture_default_str()
      ->check(CLI::IsMember({"predictor", "euclidean"}));
  recognize->add_option("words", ra->words, "Query words")->required();
  recognize->add_flag("--json", ra->json, "Print JSON");
  recognize->callback([ra] {
    if (ra->scene.empty() == ra->image.empty())
      throw InputError("ris recognize: give the scene either with --scene or with --image, exactly one of them");
    if (ra->image.empty()) {
      if (!ra->overlay.empty()) throw InputError("ris recognize: --overlay needs --image");
      const std::string flag = first_image_option(ra->vision);
      if (!flag.empty()) throw InputError("ris recognize: " + flag + " needs --image");
    }
    grounding::Store store(ra->store.db, {.create_if_missing = false, .read_only = true});
    std::vector<features::SceneObject> scene;
    vision::Frame frame;
    vision::ImageSegmentation seg;
    if (!ra->image.empty()) {
      frame.bgr = vision::read_image(ra->image);
      frame.source = ra->image;
      load_geometry(ra->vision).apply(frame);
      seg = vision::ImageSegmenter(segmentation_params(ra->vision)).segment(frame);
      scene = vision::scene_objects(seg, vision::image_feature_subset(store.schema()));
    } else {
      scene = inference::read_scene(ra->scene, store.dimension());
    }
    auto predictor = make_predictor(ra->predict);
    const inference::Prediction p = predictor->predict(store.cloud_of(ra->words), ra->words);
    const inference::Ranking r = inference::recognize(p, store.schema(), scene, inference::parse_metric(ra->metric));
    if (!ra->overlay.empty()) {
      std::vector<std::string> labels;
      for (std::size_t k = 0; k < scene.size(); ++k) labels.push_back(scene[k].label);
      for (std::size_t i = 0; i < r.matches.size(); ++i)
        labels[r.matches[i].index] += fmt::format(" {}. d={:.2f}", i + 1, r.matches[i].distance);
      std::optional<std::size_t> winner;
      if (!r.matches.empty()) winner = r.matches[0].index;
      vision::write_image(ra->overlay, vision::draw_overlay(frame.bgr, seg, labels, winner));
    }
    if (ra->json) {
      nlohmann::json ranked = nlohmann::json::array();
      for (const auto& m : r.matches) {
        nlohmann::json o = {{"index", m.index}, {"label", scene[m.index].label}, {"distance", m.distance}};
        if (scene[m.index].position) {
          const auto& x = *scene[m.index].position;
          o["position"] = {x.x(), x.y(), x.z()};
        }
        ranked.push_back(o);
      }
      std::cout << nlohmann::json{{"metric", r.metric}, {"ranking", ranked}, {"prediction", p.to_json(store.schema())}}
                       .dump(2)
                << "\n";
      return;
    }
    if (r.matches.empty()) {
      std::cout << "The scene has no objects.\n";
      return;
    }
    std::cout << fmt::format("{} objects ranked by {} distance to the {} prediction{}:\n", r.matches.size(), r.metric,
                             p.algorithm, p.low_confidence ? " [LOW CONFIDENCE]" : "");
    for (std::size_t i = 0; i < r.matches.size(); ++i) {
      const auto& o = scene[r.matches[i].index];
      std::cout << fmt::format("  {:>2}. {:<20} {:>10.4f}", i + 1, o.label, r.matches[i].distance);
      if (o.position) std::cout << fmt::format("   at ({:.3f}, {:.3f}, {:.3f}) m", o.position->x(), o.position->y(), o.position->z());
      std::cout << "\n";
    }
  });
}

}  // namespace ris::app
