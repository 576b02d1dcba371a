# Benchmarks: Tessera beside the reference library, same input, same run.
#   scripts/bench [--points N] [--size N]      (builds and installs Tessera first)
# or by hand:
#   cmake -S benches -B build/benches -DCMAKE_PREFIX_PATH=<tessera prefix> -DCMAKE_BUILD_TYPE=Release
#   cmake --build build/benches && build/benches/grid_sampling && build/benches/recon_sampling
# benches/tet.cpp also needs CGAL (header-only, libcgal-dev); it is skipped without it.
# benches/delaunay.cpp needs CGAL and TetGen (libtet1.5-dev), and TBB (libtbb-dev) for
# CGAL's parallel row.
cmake_minimum_required(VERSION 3.16)
project(TesseraBenches LANGUAGES CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

find_package(Tessera REQUIRED)
find_package(VTK 9 REQUIRED COMPONENTS CommonCore CommonDataModel ImagingCore ImagingGeneral FiltersCore)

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

# Delaunay tetrahedralization against CGAL (sequential, and parallel when TBB
# and CGAL_TBB_support are found) and TetGen (libtet1.5-dev).
find_path(TETGEN_INCLUDE_DIR tetgen.h)
find_library(TETGEN_LIBRARY NAMES tet)
if(CGAL_FOUND AND TETGEN_INCLUDE_DIR AND TETGEN_LIBRARY)
  add_executable(delaunay delaunay.cpp)
  target_include_directories(delaunay PRIVATE ${TETGEN_INCLUDE_DIR})
  target_link_libraries(delaunay PRIVATE Tessera::tessera CGAL::CGAL ${TETGEN_LIBRARY})
  find_package(TBB QUIET)
  include(CGAL_TBB_support)
  if(TARGET CGAL::TBB_support)
    target_link_libraries(delaunay PRIVATE CGAL::TBB_support) # TBB::tbb, TBB::tbbmalloc, CGAL_LINKED_WITH_TBB
  else()
    message(STATUS "TBB not found: benches/delaunay.cpp runs without CGAL's parallel row")
  endif()
  set_target_properties(delaunay PROPERTIES CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON CXX_EXTENSIONS OFF)
  target_compile_options(delaunay PRIVATE -Wall -Wextra -pedantic)
else()
  message(STATUS "CGAL or TetGen not found: benches/delaunay.cpp is not built")
endif()

# Marching squares on every z-slice: tsr_grid_slices against vtkFlyingEdges2D
# and vtkMarchingSquares run slice by slice.
add_executable(slices slices.cpp)
target_link_libraries(slices PRIVATE Tessera::tessera VTK::CommonCore VTK::CommonDataModel VTK::FiltersCore)
set_target_properties(slices PROPERTIES CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON CXX_EXTENSIONS OFF)
target_compile_options(slices PRIVATE -Wall -Wextra -pedantic)

# Marching cubes against vtkFlyingEdges3D, vtkSynchronizedTemplates3D and vtkMarchingCubes.
add_executable(isosurface isosurface.cpp)
target_link_libraries(isosurface PRIVATE Tessera::tessera VTK::CommonCore VTK::CommonDataModel VTK::FiltersCore)

# Catmull-Clark subdivision against OpenSubdiv's Far (libosd-dev); Debian's
# OpenSubdiv CMake package is unusable (it names static libraries the package
# does not ship), so osdCPU is located directly.
find_path(OPENSUBDIV_INCLUDE_DIR opensubdiv/version.h)
find_library(OPENSUBDIV_CPU_LIBRARY NAMES osdCPU)
if(OPENSUBDIV_INCLUDE_DIR AND OPENSUBDIV_CPU_LIBRARY)
  add_executable(subdiv subdiv.cpp)
  target_include_directories(subdiv PRIVATE ${OPENSUBDIV_INCLUDE_DIR})
  target_link_libraries(subdiv PRIVATE Tessera::tessera ${OPENSUBDIV_CPU_LIBRARY})
  if(CGAL_FOUND)
    target_link_libraries(subdiv PRIVATE CGAL::CGAL)
    target_compile_definitions(subdiv PRIVATE TESSERA_BENCH_CGAL)
  endif()
  set_target_properties(subdiv PROPERTIES CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON CXX_EXTENSIONS OFF)
  target_compile_options(subdiv PRIVATE -Wall -Wextra -pedantic)
else()
  message(STATUS "OpenSubdiv not found: benches/subdiv.cpp is not built")
endif()

# MLCS hexahedral subdivision beside the plain multi-linear split (no
# reference library subdivides hex meshes).
add_executable(hexsubdiv hexsubdiv.cpp)
target_link_libraries(hexsubdiv PRIVATE Tessera::tessera)
set_target_properties(hexsubdiv PROPERTIES CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON CXX_EXTENSIONS OFF)
target_compile_options(hexsubdiv PRIVATE -Wall -Wextra -pedantic)

# Loop subdivision against OpenSubdiv's Far, CGAL's Loop_subdivision and
# vtkLoopSubdivisionFilter.
find_package(VTK 9 REQUIRED COMPONENTS FiltersModeling)
find_package(CGAL QUIET)
if(OPENSUBDIV_INCLUDE_DIR AND OPENSUBDIV_CPU_LIBRARY AND CGAL_FOUND)
  add_executable(subdiv_loop subdiv_loop.cpp)
  target_include_directories(subdiv_loop PRIVATE ${OPENSUBDIV_INCLUDE_DIR})
  target_link_libraries(subdiv_loop PRIVATE Tessera::tessera ${OPENSUBDIV_CPU_LIBRARY} CGAL::CGAL
    VTK::CommonCore VTK::CommonDataModel VTK::FiltersModeling)
  set_target_properties(subdiv_loop PROPERTIES CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON CXX_EXTENSIONS OFF)
  target_compile_options(subdiv_loop PRIVATE -Wall -Wextra -pedantic)
else()
  message(STATUS "OpenSubdiv or CGAL not found: benches/subdiv_loop.cpp is not built")
endif()

# Modified butterfly against vtkButterflySubdivisionFilter (VTK 9.1).
find_package(VTK 9 REQUIRED COMPONENTS FiltersModeling)
add_executable(butterfly butterfly.cpp)
target_link_libraries(butterfly PRIVATE Tessera::tessera VTK::CommonCore VTK::CommonDataModel VTK::FiltersModeling)
set_target_properties(butterfly PROPERTIES CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON CXX_EXTENSIONS OFF)
target_compile_options(butterfly PRIVATE -Wall -Wextra -pedantic)

# Volume rendering against vtkFixedPointVolumeRayCastMapper and
# vtkGPUVolumeRayCastMapper; built only where VTK's rendering modules exist
# (they need an X display at run time: scripts/bench runs it under xvfb-run).
find_package(VTK 9 QUIET COMPONENTS RenderingCore RenderingVolume RenderingOpenGL2
  RenderingVolumeOpenGL2 IOImage)
if(VTK_FOUND)
  add_executable(render render.cpp)
  target_link_libraries(render PRIVATE Tessera::tessera VTK::CommonCore VTK::CommonDataModel
    VTK::RenderingCore VTK::RenderingVolume VTK::RenderingOpenGL2 VTK::RenderingVolumeOpenGL2 VTK::IOImage)
  # Registers the OpenGL implementations of the render window and the mappers.
  vtk_module_autoinit(TARGETS render MODULES VTK::RenderingOpenGL2 VTK::RenderingVolumeOpenGL2)
  set_target_properties(render PROPERTIES CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON CXX_EXTENSIONS OFF)
  target_compile_options(render PRIVATE -Wall -Wextra -pedantic)
else()
  message(STATUS "VTK's rendering modules not found: benches/render.cpp is not built")
endif()

# Contour tiling against vtkVoxelContoursToSurfaceFilter (VTK 9.1).
find_package(VTK 9 REQUIRED COMPONENTS FiltersGeneral)
add_executable(tiling tiling.cpp)
target_link_libraries(tiling PRIVATE Tessera::tessera VTK::CommonCore VTK::CommonDataModel VTK::FiltersGeneral)
if(TETGEN_INCLUDE_DIR AND TETGEN_LIBRARY)
  target_include_directories(tiling PRIVATE ${TETGEN_INCLUDE_DIR})
  target_link_libraries(tiling PRIVATE ${TETGEN_LIBRARY})
  target_compile_definitions(tiling PRIVATE TESSERA_HAVE_TETGEN)
endif()
set_target_properties(tiling PROPERTIES CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON CXX_EXTENSIONS OFF)
target_compile_options(tiling PRIVATE -Wall -Wextra -pedantic)
