// Watching the simulated arm move: frames to a recording (--record) and a window (--view).
#pragma once

#include <fmt/format.h>

#include <memory>
#include <string>
#include <vector>

#include "ris/sim/viewer.h"
#include "ris/sim/world.h"
#include "ris/vision/frame_recorder.h"

namespace ris::app {

// While the arm moves: frames to --record, and the --view window.
struct Watching {
  sim::SimWorld& world;
  std::unique_ptr<vision::FrameRecorder> recorder;
  std::unique_ptr<sim::Viewer> viewer;
  std::vector<int> ids;
  Watching(sim::SimWorld& w, const std::string& path, double fps, bool view) : world(w) {
    if (view) {
      viewer = std::make_unique<sim::Viewer>(w.model(), "ris: the simulated world");
      ids.push_back(w.watch([this](sim::SimWorld& s) { viewer->show(s.model(), s.data(), s.ink_lines()); }, 60.0));
    }
    if (!path.empty()) {
      recorder = std::make_unique<vision::FrameRecorder>(path, fps);
      ids.push_back(w.record([this](const vision::Frame& f) { recorder->write(f); }, fps));
    }
  }
  ~Watching() {
    for (const int id : ids) world.unwatch(id);
  }
  /// Stops recording and viewing the motion.
  void finish() {
    for (const int id : ids) world.unwatch(id);
    ids.clear();
  }
  /// The window stays on the last state until the person closes it.
  void hold() {
    if (viewer) viewer->hold(world.model(), world.data(), world.ink_lines());
  }
  std::string summary(const std::string& path) const {
    return recorder ? fmt::format("; {} frames recorded to {}", recorder->frames(), path) : "";
  }
};

}  // namespace ris::app
