#include "ris/execution/demonstrations.h"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <optional>
#include <random>

#include "ris/core/error.h"
#include "ris/core/seed.h"
#include "ris/vision/image_features.h"
#include "ris/sim/hand_eye.h"
#include "ris/vision/image_segmentation.h"

namespace ris::execution {

const std::vector<std::string>& demonstrable_actions() {
  static const std::vector<std::string> a = {"wax", "wax_cw", "push", "push_left", "lift", "lift_low", "place", "paint"};
  return a;
}

void DemoParams::validate() const {
  if (!(mean_duration_s >= 1.0 && mean_duration_s <= 60.0))
    throw InputError(fmt::format("demonstrations: mean_duration_s = {} must be in [1, 60]", mean_duration_s));
  if (!(tempo_spread >= 0.0 && tempo_spread < 0.9)) throw InputError(fmt::format("demonstrations: tempo_spread = {} must be in [0, 0.9)", tempo_spread));
  if (!(path_spread >= 0.0 && path_spread < 0.5)) throw InputError(fmt::format("demonstrations: path_spread = {} must be in [0, 0.5)", path_spread));
  if (!(noise_m >= 0.0 && noise_m < 0.05)) throw InputError(fmt::format("demonstrations: noise_m = {} must be in [0, 0.05)", noise_m));
  if (!(sample_hz >= 2.0 && sample_hz <= 100.0)) throw InputError(fmt::format("demonstrations: sample_hz = {} must be in [2, 100]", sample_hz));
  if (!(size_m > 0.005 && size_m < 0.2)) throw InputError(fmt::format("demonstrations: size_m = {} must be in (0.005, 0.2)", size_m));
  if (!centre.allFinite()) throw InputError("demonstrations: the centre is not finite");
}

sim::Box demonstration_box() {
  sim::Box b;
  b.name = "green_box";
  b.color = "green";
  b.half_x = b.half_y = b.half_z = 0.03;
  b.carried = true;
  return b;
}

std::vector<FeatureTrajectory> demonstrate(const std::string& action, int count, const DemoParams& p) {
  p.validate();
  const auto& known = demonstrable_actions();
  if (std::find(known.begin(), known.end(), action) == known.end())
    throw InputError(fmt::format("unknown action '{}': the demonstrations know {}", action, fmt::join(known, ", ")));
  if (count < 1 || count > 1000) throw InputError(fmt::format("demonstrations: count = {} must be in 1..1000", count));
  sim::Box box = demonstration_box();
  box.x = p.centre.x();
  box.y = p.centre.y();
  sim::TabletopScene scene;
  watch_actions_from_persons_side(scene);  // as the rollouts are watched
  scene.boxes.push_back(box);
  scene.world = p.sensor == Sensor::camera ? p.world : sim::WorldKind::ideal;
  scene.imperfections.seed = derive_seed(p.seed, "imperfections");
  sim::SimWorld world(scene);  // the arm stays home, out of the camera's view
  if (p.sensor == Sensor::camera) sim::calibrate_world(world, {});  // a realistic camera calibrates first
  vision::ImageSegmenter segmenter(sim::tabletop_segmentation(scene.world));
  const double rest_z = scene.table_height + box.half_z;
  std::mt19937_64 rng(derive_seed(p.seed, action));
  auto uniform = [&](double spread) { return std::uniform_real_distribution<double>(1.0 - spread, 1.0 + spread)(rng); };
  std::normal_distribution<double> tremor(0.0, p.noise_m);
  std::vector<FeatureTrajectory> out;
  for (int r = 0; r < count; ++r) {
    const double duration = p.mean_duration_s * uniform(p.tempo_spread), size = p.size_m * uniform(p.path_spread);
    const double phase = 2 * M_PI * p.path_spread * std::uniform_real_distribution<double>(-0.5, 0.5)(rng);
    const int samples = std::max(2, int(std::lround(duration * p.sample_hz)) + 1);
    FeatureTrajectory t;
    t.values.resize(samples, p.color_feature ? 4 : 3);
    std::optional<Eigen::Vector3d> last_seen;
    for (int k = 0; k < samples; ++k) {
      const double s = double(k) / (samples - 1);
      Eigen::Vector3d at(p.centre.x(), p.centre.y(), rest_z);
      Eigen::Vector4d rgba(0.1, 0.7, 0.15, 1.0);  // green
      if (action == "wax" || action == "wax_cw") {
        const double a = (action == "wax" ? 1 : -1) * 4 * M_PI * s + phase;  // two circles from the circle's +x side
        at.x() += size * std::cos(a);
        at.y() += size * std::sin(a);
      } else if (action == "push" || action == "push_left") {
        at.x() += (action == "push" ? 1 : -1) * size * (2 * s - 1);
      } else if (action == "lift" || action == "lift_low") {
        at.z() += (action == "lift" ? 2 : 1) * size * std::sin(M_PI * s);
      } else if (action == "place") {  // up in the first third, across in the second, down in the last
        const double up = std::clamp(3 * s, 0.0, 1.0), across = std::clamp(3 * s - 1, 0.0, 1.0),
                     down = std::clamp(3 * s - 2, 0.0, 1.0);
        const auto ease = [](double u) { return 0.5 - 0.5 * std::cos(M_PI * u); };
        at.x() += 2 * size * (ease(across) - 0.5);
        at.z() += 2 * size * (ease(up) - ease(down));
      } else {  // paint: green to red, in place
        rgba.head<3>() = (1 - s) * Eigen::Vector3d(0.1, 0.7, 0.15) + s * Eigen::Vector3d(0.85, 0.1, 0.1);
      }
      for (int c = 0; c < 3; ++c) at[c] += tremor(rng);
      world.set_marker(box.name, at);
      world.set_color(box.name, rgba);
      t.times.push_back(s * duration);
      Eigen::Vector3d seen = at;
      double red = rgba[0] / rgba.head<3>().sum();
      if (p.sensor == Sensor::camera) {
        // The box: at first the object at the centre of the gaze, then the one nearest where the box was last
        // seen (the camera also sees the arm's pedestal at the far edge of its view).
        const vision::ImageSegmentation seg = segmenter.segment(world.render());
        const vision::ImageObject* o = nullptr;
        for (std::size_t i = 0; i < seg.objects.size(); ++i) {
          const auto& c = seg.objects[i];
          if (!c.robot) continue;
          if (!last_seen ? seg.gaze == i : (!o || (*c.robot - *last_seen).norm() < (*o->robot - *last_seen).norm())) o = &c;
        }
        // A person's hand moves the box a few millimetres between frames; farther is something else.
        constexpr double kTrack_m = 0.05;
        if (o && last_seen && (*o->robot - *last_seen).norm() > kTrack_m) o = nullptr;
        if (!o)
          throw InputError(fmt::format("demonstrations: the camera lost the box of '{}' at {:.2f} s", action, s * duration));
        seen = *o->robot;
        last_seen = seen;
        const double sum = o->features[vision::kRMean] + o->features[vision::kGMean] + o->features[vision::kBMean];
        red = sum > 0 ? o->features[vision::kRMean] / sum : 0.0;
      }
      t.values.row(k).head<3>() = seen.transpose();
      if (p.color_feature) t.values(k, 3) = red;
    }
    out.push_back(std::move(t));
  }
  return out;
}

}  // namespace ris::execution
