#include "ris/sim/viewer.h"

#include <EGL/egl.h>
#include <GLFW/glfw3.h>

#include <chrono>
#include <cstdlib>
#include <fmt/format.h>
#include <thread>

#include "ris/core/error.h"

namespace ris::sim {

namespace {
bool glfw_ready() {
  static const bool ok = [] {
    if (!std::getenv("DISPLAY") && !std::getenv("WAYLAND_DISPLAY")) return false;
    return glfwInit() == GLFW_TRUE;
  }();
  return ok;
}
// The offscreen camera's EGL context and this window's context take turns on the thread: release the one before
// making the other current (GLX refuses a thread that still holds an EGL context).
void release_egl() {
  if (eglGetCurrentContext() != EGL_NO_CONTEXT)
    eglMakeCurrent(eglGetCurrentDisplay(), EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
}
}  // namespace

struct Viewer::Impl {
  GLFWwindow* window = nullptr;
  mjvScene scene;
  mjvCamera camera;
  mjvOption option;
  mjrContext context;
  bool left = false, right = false;
  double last_x = 0, last_y = 0;
  double sim_start = -1.0;
  std::chrono::steady_clock::time_point wall_start;
  const mjModel* model = nullptr;
};

bool Viewer::display_available() { return glfw_ready(); }

Viewer::Viewer(const Model& model, const std::string& title, int width, int height) : impl_(std::make_unique<Impl>()) {
  if (!glfw_ready())
    throw EnvironmentError("viewer: no display ($DISPLAY and $WAYLAND_DISPLAY are unset, or GLFW cannot open it); "
                     "record frames with --record instead");
  if (width < 64 || height < 64) throw InputError(fmt::format("viewer: window {}x{} is too small", width, height));
  Impl& v = *impl_;
  release_egl();  // GLFW makes the new context current while it creates it
  v.window = glfwCreateWindow(width, height, title.c_str(), nullptr, nullptr);
  if (!v.window) throw EnvironmentError("viewer: GLFW could not open a window with an OpenGL context");
  glfwMakeContextCurrent(v.window);
  glfwSwapInterval(1);
  v.model = model.get();
  mjv_defaultScene(&v.scene);
  mjv_defaultCamera(&v.camera);
  mjv_defaultOption(&v.option);
  mjr_defaultContext(&v.context);
  mjv_makeScene(model.get(), &v.scene, 20000);
  mjr_makeContext(model.get(), &v.context, mjFONTSCALE_150);
  mjr_setBuffer(mjFB_WINDOW, &v.context);
  glfwMakeContextCurrent(nullptr);
  // Looking at the table from the person's side.
  v.camera.type = mjCAMERA_FREE;
  v.camera.lookat[0] = 0.0;
  v.camera.lookat[1] = -0.1;
  v.camera.lookat[2] = 0.5;
  v.camera.distance = 2.0;
  v.camera.azimuth = 60;
  v.camera.elevation = -30;
  glfwSetWindowUserPointer(v.window, &v);
  glfwSetMouseButtonCallback(v.window, [](GLFWwindow* w, int, int, int) {
    auto* s = static_cast<Impl*>(glfwGetWindowUserPointer(w));
    s->left = glfwGetMouseButton(w, GLFW_MOUSE_BUTTON_LEFT) == GLFW_PRESS;
    s->right = glfwGetMouseButton(w, GLFW_MOUSE_BUTTON_RIGHT) == GLFW_PRESS;
    glfwGetCursorPos(w, &s->last_x, &s->last_y);
  });
  glfwSetCursorPosCallback(v.window, [](GLFWwindow* w, double x, double y) {
    auto* s = static_cast<Impl*>(glfwGetWindowUserPointer(w));
    const double dx = x - s->last_x, dy = y - s->last_y;
    s->last_x = x;
    s->last_y = y;
    if (!s->left && !s->right) return;
    int win_w = 1, win_h = 1;
    glfwGetWindowSize(w, &win_w, &win_h);
    mjv_moveCamera(s->model, s->left ? mjMOUSE_ROTATE_V : mjMOUSE_MOVE_V, dx / win_h, dy / win_h, &s->scene, &s->camera);
  });
  glfwSetScrollCallback(v.window, [](GLFWwindow* w, double, double dy) {
    auto* s = static_cast<Impl*>(glfwGetWindowUserPointer(w));
    mjv_moveCamera(s->model, mjMOUSE_ZOOM, 0, -0.05 * dy, &s->scene, &s->camera);
  });
}

Viewer::~Viewer() {
  if (impl_->window) {
    release_egl();
    glfwMakeContextCurrent(impl_->window);
    mjr_freeContext(&impl_->context);
    mjv_freeScene(&impl_->scene);
    glfwMakeContextCurrent(nullptr);
    glfwDestroyWindow(impl_->window);
  }
}

bool Viewer::show(const Model& model, const Data& data, const SceneLines& lines) {
  Impl& v = *impl_;
  if (glfwWindowShouldClose(v.window)) return false;
  // Pace: simulated time no faster than wall time.
  const double t = data.get()->time;
  if (v.sim_start < 0 || t < v.sim_start) {
    v.sim_start = t;
    v.wall_start = std::chrono::steady_clock::now();
  }
  std::this_thread::sleep_until(v.wall_start + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                                   std::chrono::duration<double>(t - v.sim_start)));
  release_egl();
  glfwMakeContextCurrent(v.window);
  mjv_updateScene(model.get(), const_cast<mjData*>(data.get()), &v.option, nullptr, &v.camera, mjCAT_ALL, &v.scene);
  add_lines(v.scene, lines);
  mjrRect viewport{0, 0, 0, 0};
  glfwGetFramebufferSize(v.window, &viewport.width, &viewport.height);
  mjr_render(viewport, &v.scene, &v.context);
  glfwSwapBuffers(v.window);
  glfwMakeContextCurrent(nullptr);
  glfwPollEvents();
  return !glfwWindowShouldClose(v.window);
}

void Viewer::hold(const Model& model, const Data& data, const SceneLines& lines) {
  impl_->sim_start = -1.0;
  while (show(model, data, lines)) std::this_thread::sleep_for(std::chrono::milliseconds(15));
}

}  // namespace ris::sim
