# The lumen analysis: gas regions (run labelling), the lumen's distance grid, the centerline and the
# gas segments of a volume. Analysis of a loaded volume, not I/O: plain C++ on renderer's Volume.
add_library(corridor_lumen STATIC air_regions.cpp lumen_grid.cpp lumen_centerline.cpp gas_segments.cpp colon_path.cpp)
target_sources(corridor_lumen PRIVATE colon_segments.cpp)
target_sources(corridor_lumen PRIVATE path_correspondence.cpp)
target_sources(corridor_lumen PRIVATE electronic_cleansing.cpp)
corridor_headers(corridor_lumen PUBLIC io/lumen/air_regions.h io/lumen/gas_segments.h io/lumen/lumen_centerline.h io/lumen/colon_path.h
  io/lumen/electronic_cleansing.h io/lumen/path_correspondence.h io/lumen/colon_segments.h)
target_link_libraries(corridor_lumen PUBLIC corridor_renderer PRIVATE TBB::tbb corridor_warnings)
