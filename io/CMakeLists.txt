# Volume, path, transfer-function and image files; the synthetic colon; the lumen centerline.
# VTK and GDCM stay inside this library.
find_package(VTK 9.1 REQUIRED COMPONENTS CommonCore CommonDataModel IOImage IOXML)
find_package(ZLIB REQUIRED)
# libdeflate decodes a whole compressed payload about three times as fast as zlib (which stays for
# streams it cannot take in one call, and words the errors).
pkg_check_modules(LIBDEFLATE REQUIRED IMPORTED_TARGET GLOBAL libdeflate)
# GDCM's own CMake config on Debian references tool binaries that are not installed and warns
# at length; the headers and the core libraries are all that is needed.
find_path(GDCM_INCLUDE_DIR gdcmImageReader.h PATH_SUFFIXES gdcm-3.0 REQUIRED)
foreach(lib gdcmMSFF gdcmDSED gdcmCommon)
  find_library(${lib}_LIBRARY ${lib} REQUIRED)
  list(APPEND GDCM_CORE_LIBRARIES ${${lib}_LIBRARY})
endforeach()

# The header parsers have no dependencies beyond glm so the fuzz targets can build them alone.
add_library(corridor_volume_header STATIC volume_header.cpp)
corridor_headers(corridor_volume_header PUBLIC io/volume_header.h)
target_link_libraries(corridor_volume_header PUBLIC glm::glm PRIVATE corridor_warnings)

# The volume loader: loadVolume's dispatch table (volume_io.cpp), one reader per format, the payload
# decoder and the one HU conversion they share. Listed apart so the loader fuzz target builds them.
set(CORRIDOR_VOLUME_LOADER_SOURCES volume_io.cpp volume_file.cpp voxel_payload.cpp hu_conversion.cpp
  metaimage_reader.cpp metaimage_writer.cpp nrrd_reader.cpp nifti_reader.cpp vtk_xml_image_reader.cpp dicom_series.cpp
  axis_aligned_grid.cpp memory_budget.cpp stderr_capture.cpp durable_file.cpp)
list(TRANSFORM CORRIDOR_VOLUME_LOADER_SOURCES PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/
  OUTPUT_VARIABLE CORRIDOR_VOLUME_LOADER_PATHS)
set(CORRIDOR_VOLUME_LOADER_SOURCES ${CORRIDOR_VOLUME_LOADER_PATHS} CACHE INTERNAL "volume loader sources")

add_library(corridor_io STATIC path_file.cpp png_image.cpp text_file.cpp transfer_function_file.cpp ${CORRIDOR_VOLUME_LOADER_SOURCES})
# Private: the readers' internals (volume_file.h, volume_readers.h, voxel_payload.h, hu_conversion.h,
# vtk_volume_image.h, ...).
corridor_headers(corridor_io PUBLIC io/dicom_series.h io/durable_file.h io/path_file.h io/png_image.h io/volume_io.h
  io/text_file.h io/transfer_function_file.h io/median.h)
target_link_libraries(corridor_io PUBLIC corridor_renderer corridor_volume_header
  PRIVATE ${VTK_LIBRARIES} ${GDCM_CORE_LIBRARIES} ZLIB::ZLIB PkgConfig::LIBDEFLATE TBB::tbb PkgConfig::STB corridor_warnings)
target_include_directories(corridor_io SYSTEM PRIVATE ${GDCM_INCLUDE_DIR})
vtk_module_autoinit(TARGETS corridor_io MODULES ${VTK_LIBRARIES})

# VTK's CPU ray caster, timed by `corridor bench --vtk` for scale. Kept apart so the loaders do not
# link VTK's rendering modules.
find_package(VTK 9.1 REQUIRED COMPONENTS RenderingCore RenderingVolume RenderingOpenGL2 RenderingVolumeOpenGL2)
add_library(corridor_vtk_reference STATIC vtk_reference_caster.cpp)
corridor_headers(corridor_vtk_reference PUBLIC io/vtk_reference_caster.h)  # and io/vtk_volume_image.h privately
target_link_libraries(corridor_vtk_reference PUBLIC corridor_renderer PRIVATE ${VTK_LIBRARIES} corridor_warnings)
vtk_module_autoinit(TARGETS corridor_vtk_reference MODULES ${VTK_LIBRARIES})

# The median every report and benchmark shares (io/median.h).
target_sources(corridor_io PRIVATE median.cpp)
