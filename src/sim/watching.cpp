#include "ris/sim/watching.h"

#include <fmt/format.h>

namespace ris::sim {

Watching::Watching(SimWorld& world, const WatchingParams& params) : world_(world), params_(params) {
  if (params.view) {
    viewer_ = std::make_unique<Viewer>(world.model(), "ris: the simulated world");
    ids_.push_back(world.watch([this](SimWorld& s) { viewer_->show(s.model(), s.data(), s.ink_lines()); }, 60.0));
  }
  if (!params.record.empty()) {
    recorder_ = std::make_unique<vision::FrameRecorder>(params.record, params.fps);
    ids_.push_back(world.record([this](const vision::Frame& f) { recorder_->write(f); }, params.fps));
  }
}

Watching::~Watching() { finish(); }

void Watching::finish() {
  for (const int id : ids_) world_.unwatch(id);
  ids_.clear();
}

void Watching::hold() {
  if (viewer_) viewer_->hold(world_.model(), world_.data(), world_.ink_lines());
}

std::string Watching::summary() const {
  return recorder_ ? fmt::format("; {} frames recorded to {}", recorder_->frames(), params_.record.string()) : "";
}

}  // namespace ris::sim
