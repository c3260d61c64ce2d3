# Volume, path, transfer-function and image files; the synthetic colon. VTK stays inside this library.
find_package(VTK 9.1 REQUIRED COMPONENTS CommonCore CommonDataModel IOImage IOXML)

add_library(corridor_io STATIC phantom_colon.cpp path_file.cpp png_image.cpp volume_io.cpp)
target_include_directories(corridor_io PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(corridor_io PUBLIC corridor_renderer
  PRIVATE ${VTK_LIBRARIES} TBB::tbb PkgConfig::STB corridor_warnings)
vtk_module_autoinit(TARGETS corridor_io MODULES ${VTK_LIBRARIES})
