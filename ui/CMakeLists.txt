# The viewer. corridor_ui_core is plain C++ (navigation, the autopilot, which is corridor_scene's
# centerline follower, Auto-mode timing, the render worker, the scan loader thread) and is tested
# headless; corridor_ui adds ImGui, the GL frame path, the GLFW window and the OSMesa offscreen context.
find_package(PkgConfig REQUIRED)
pkg_check_modules(IMGUI REQUIRED IMPORTED_TARGET imgui)
pkg_check_modules(GLFW3 REQUIRED IMPORTED_TARGET glfw3)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
find_package(Threads REQUIRED)

add_library(corridor_ui_core STATIC
  input_events.cpp fly_camera.cpp lumen_guard.cpp auto_mode.cpp render_worker.cpp
  navigator.cpp scene_loader.cpp frame_budget.cpp viewer_report.cpp thread_cpu.cpp flight_quality.cpp)
corridor_headers(corridor_ui_core PUBLIC ui/auto_mode.h ui/autopilot.h ui/fly_camera.h ui/frame_budget.h
  ui/input_events.h ui/lumen_guard.h ui/navigator.h ui/render_worker.h ui/scene_loader.h ui/thread_cpu.h ui/viewer_report.h
  ui/viewer_scene.h ui/viewer_keys.h ui/flight_quality.h)
target_link_libraries(corridor_ui_core PUBLIC corridor_renderer corridor_io corridor_scene Threads::Threads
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
target_include_directories(corridor_imgui_gl PUBLIC /usr/include/imgui/backends)
corridor_headers(corridor_imgui_gl PUBLIC ui/gl_loader.h ui/gl_proc.h)
target_compile_definitions(corridor_imgui_gl PUBLIC IMGUI_IMPL_OPENGL_LOADER_CUSTOM)
target_link_libraries(corridor_imgui_gl PUBLIC PkgConfig::IMGUI ${CMAKE_DL_LIBS})

add_library(corridor_ui STATIC viewer_app.cpp viewer_panel.cpp input_routing.cpp frame_presenter.cpp offscreen_session.cpp window_session.cpp
  viewer_run.cpp reading_view.cpp)
target_link_libraries(corridor_ui PUBLIC corridor_ui_core corridor_reading corridor_imgui_gl corridor_io
  PRIVATE corridor_shaders PkgConfig::GLFW3 PkgConfig::OSMESA corridor_warnings)
# Private: the frame presenter and the offscreen and window sessions (the screenshot tests see them).
corridor_headers(corridor_ui PUBLIC ui/input_routing.h ui/overlay_texture.h ui/reading_view.h ui/viewer_app.h
  ui/viewer_run.h
  ui/reading/coverage_tracker.h ui/reading/segment_jobs.h ui/reading/session_keeper.h ui/reading/slice_column.h)
# The reading view's parts (ImGui and the viewer's types, so in corridor_ui though they sit in ui/reading/):
# the coverage build, the gas segment jobs, the session keeper, the slice column and the panel section.
target_sources(corridor_ui PRIVATE reading/coverage_tracker.cpp reading/segment_jobs.cpp reading/session_keeper.cpp
  reading/slice_column.cpp reading/reading_panel.cpp)
add_subdirectory(reading)
