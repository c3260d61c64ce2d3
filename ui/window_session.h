#pragma once
// The GLFW 3.3 window with an OpenGL 3.3 core context. Its callbacks turn GLFW input into
// InputEvents for the ViewerApp; it knows nothing else about the viewer.
#include <functional>
#include <string>

#include "ui/gl_proc.h"
#include "ui/input_events.h"

struct GLFWwindow;

namespace corridor::ui {

class GlfwWindow {
 public:
  // Throws std::runtime_error (one line) when there is no display or no 3.3 core context.
  GlfwWindow(int width, int height, const std::string& title, std::function<void(const InputEvent&)> sink);
  ~GlfwWindow();
  GlfwWindow(const GlfwWindow&) = delete;
  GlfwWindow& operator=(const GlfwWindow&) = delete;

  static GlProcLookup procLookup();
  bool shouldClose() const;
  void pollEvents();
  void swapBuffers();
  void framebufferSize(int& width, int& height) const;
  double timeS() const;  // glfwGetTime

 private:
  GLFWwindow* window_ = nullptr;
  std::function<void(const InputEvent&)> sink_;
};

}  // namespace corridor::ui
