# Benchmarks: Tessera beside the reference library, same input, same run.
#   scripts/bench [--points N] [--size N]      (builds and installs Tessera first)
# or by hand:
#   cmake -S benches -B build/benches -DCMAKE_PREFIX_PATH=<tessera prefix> -DCMAKE_BUILD_TYPE=Release
#   cmake --build build/benches && build/benches/grid_sampling && build/benches/recon_sampling
# benches/tet.cpp also needs CGAL (header-only, libcgal-dev); it is skipped without it.
cmake_minimum_required(VERSION 3.16)
project(TesseraBenches LANGUAGES CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

find_package(Tessera REQUIRED)
find_package(VTK 9 REQUIRED COMPONENTS CommonCore CommonDataModel ImagingCore ImagingGeneral)

add_executable(grid_sampling grid_sampling.cpp)
target_link_libraries(grid_sampling PRIVATE Tessera::tessera VTK::CommonCore VTK::CommonDataModel VTK::ImagingCore)
set_target_properties(grid_sampling PROPERTIES CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON CXX_EXTENSIONS OFF)
target_compile_options(grid_sampling PRIVATE -Wall -Wextra -pedantic)

add_executable(recon_sampling recon_sampling.cpp)
target_link_libraries(recon_sampling PRIVATE Tessera::tessera VTK::CommonCore VTK::CommonDataModel VTK::ImagingCore)
set_target_properties(recon_sampling PROPERTIES CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON CXX_EXTENSIONS OFF)
target_compile_options(recon_sampling PRIVATE -Wall -Wextra -pedantic)

add_executable(filter filter.cpp)
target_link_libraries(filter PRIVATE Tessera::tessera VTK::CommonCore VTK::CommonDataModel VTK::ImagingGeneral)
set_target_properties(filter PROPERTIES CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON CXX_EXTENSIONS OFF)
target_compile_options(filter PRIVATE -Wall -Wextra -pedantic)

add_executable(bilateral bilateral.cpp)
target_link_libraries(bilateral PRIVATE Tessera::tessera)
set_target_properties(bilateral PROPERTIES CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON CXX_EXTENSIONS OFF)
target_compile_options(bilateral PRIVATE -Wall -Wextra -pedantic)

# Tetrahedral meshes against VTK (links, neighbours, vtkStaticCellLocator) and
# CGAL (Delaunay_triangulation_3::locate); CGAL provides the Delaunay mesh.
find_package(CGAL QUIET)
if(CGAL_FOUND)
  add_executable(tet tet.cpp)
  target_link_libraries(tet PRIVATE Tessera::tessera CGAL::CGAL VTK::CommonCore VTK::CommonDataModel)
  set_target_properties(tet PROPERTIES CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON CXX_EXTENSIONS OFF)
  target_compile_options(tet PRIVATE -Wall -Wextra -pedantic)
else()
  message(STATUS "CGAL not found: benches/tet.cpp is not built")
endif()
