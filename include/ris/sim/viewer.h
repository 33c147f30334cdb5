// A window onto the simulated world (GLFW), for a person watching the robot: a free camera around the table
// (drag with the left button to turn, the right button to pan, scroll to zoom), paced to real time.
// Needs a display; Viewer::display_available() says whether one exists, and the constructor throws
// InputError naming what is missing when it does not.
#pragma once

#include <memory>
#include <string>

#include "ris/sim/mujoco.h"
#include "ris/sim/offscreen_camera.h"

namespace ris::sim {

class Viewer {
 public:
  /// True when $DISPLAY or $WAYLAND_DISPLAY is set and GLFW can initialize.
  static bool display_available();
  Viewer(const Model& model, const std::string& title, int width = 1024, int height = 768);
  ~Viewer();
  Viewer(const Viewer&) = delete;
  Viewer& operator=(const Viewer&) = delete;
  /// Draws the state of `data` (with `lines`, e.g. the ink), waiting first so that simulated time runs no faster
  /// than wall time. Returns false once the person closed the window.
  bool show(const Model& model, const Data& data, const SceneLines& lines = {});
  /// Keeps the window open on the last state until the person closes it.
  void hold(const Model& model, const Data& data, const SceneLines& lines = {});

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace ris::sim
