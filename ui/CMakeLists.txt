# The viewer. corridor_ui_core is plain C++ (navigation, autopilot, Auto-mode timing, the render
# worker, the scan loader thread) and is tested headless; corridor_ui adds ImGui, the GL frame path, the GLFW window and the
# OSMesa offscreen context.
find_package(PkgConfig REQUIRED)
pkg_check_modules(IMGUI REQUIRED IMPORTED_TARGET imgui)
pkg_check_modules(GLFW3 REQUIRED IMPORTED_TARGET glfw3)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
find_package(Threads REQUIRED)

add_library(corridor_ui_core STATIC
  input_events.cpp fly_camera.cpp lumen_guard.cpp autopilot.cpp auto_mode.cpp render_worker.cpp
  navigator.cpp scene_loader.cpp frame_budget.cpp viewer_report.cpp scan_start.cpp)
target_include_directories(corridor_ui_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(corridor_ui_core PUBLIC corridor_renderer corridor_io Threads::Threads
  PRIVATE corridor_warnings)

# Our own build of the ImGui OpenGL3 backend: the prebuilt one in libimgui.a finds GL through GLX
# only. This copy reads its function pointers from gl_loader (filled from glfwGetProcAddress or
# OSMesaGetProcAddress), so the window and the offscreen screenshots share one backend and no GL
# library is linked at all.
find_file(IMGUI_OPENGL3_BACKEND_SOURCE imgui_impl_opengl3.cpp
  PATHS /usr/share/doc/libimgui-dev/examples/backends REQUIRED NO_DEFAULT_PATH)
add_library(corridor_imgui_gl STATIC imgui_impl_opengl3_custom.cpp gl_loader.cpp)
set_source_files_properties(imgui_impl_opengl3_custom.cpp PROPERTIES
  COMPILE_DEFINITIONS "IMGUI_OPENGL3_BACKEND_SOURCE=\"${IMGUI_OPENGL3_BACKEND_SOURCE}\"")
target_include_directories(corridor_imgui_gl PUBLIC ${PROJECT_SOURCE_DIR} /usr/include/imgui/backends)
target_compile_definitions(corridor_imgui_gl PUBLIC IMGUI_IMPL_OPENGL_LOADER_CUSTOM)
target_link_libraries(corridor_imgui_gl PUBLIC PkgConfig::IMGUI ${CMAKE_DL_LIBS})

add_library(corridor_ui STATIC viewer_app.cpp viewer_panel.cpp input_routing.cpp frame_presenter.cpp offscreen_session.cpp window_session.cpp
  viewer_run.cpp reading_view.cpp)
target_link_libraries(corridor_ui PUBLIC corridor_ui_core corridor_reading corridor_imgui_gl corridor_io
  PRIVATE corridor_shaders PkgConfig::GLFW3 PkgConfig::OSMESA corridor_warnings)
add_subdirectory(reading)
