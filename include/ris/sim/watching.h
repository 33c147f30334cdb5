// Watching the simulated arm move: the camera's frames to a recording, and the world in a window.
#pragma once

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "ris/sim/viewer.h"
#include "ris/sim/world.h"
#include "ris/vision/frame_recorder.h"

namespace ris::sim {

struct WatchingParams {
  /// Where the camera's frames go while the world runs: a folder of PNG frames or a .mp4/.avi video ("": none).
  std::filesystem::path record;
  double fps = 25.0;   ///< Recorded frames per simulated second (SimWorld::record checks it).
  bool view = false;   ///< Show the world in a window (needs a display), no faster than wall time.
};

/// While it lives, everything `world` simulates is recorded and shown as `params` says; it stops on finish() or
/// when destroyed. Throws InputError when the recording cannot be created or the rate is out of range, EnvironmentError when a
/// window is asked for without a display.
class Watching {
 public:
  Watching(SimWorld& world, const WatchingParams& params);
  ~Watching();
  Watching(const Watching&) = delete;
  Watching& operator=(const Watching&) = delete;

  /// Stops recording and showing the world.
  void finish();
  /// Keeps the window on the last state until the person closes it (nothing without a window).
  void hold();
  /// Frames recorded so far.
  std::size_t frames() const { return recorder_ ? recorder_->frames() : 0; }
  /// "; N frames recorded to PATH", or "" when nothing is recorded: for a command's summary line.
  std::string summary() const;

 private:
  SimWorld& world_;
  WatchingParams params_;
  std::unique_ptr<vision::FrameRecorder> recorder_;
  std::unique_ptr<Viewer> viewer_;
  std::vector<int> ids_;
};

}  // namespace ris::sim
