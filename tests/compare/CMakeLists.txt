# Validates Tessera, through its installed C ABI and C++ wrapper, against the
# reference libraries (VTK 9; CGAL, TetGen and OpenSubdiv are located for
# later tests) and exercises the ABI's error paths.
#
#   cmake -S tests/compare -B build/compare -DCMAKE_PREFIX_PATH=<tessera prefix>
#   cmake --build build/compare && ctest --test-dir build/compare --output-on-failure
cmake_minimum_required(VERSION 3.16)
project(TesseraCompare LANGUAGES C CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

find_package(Tessera REQUIRED)
find_package(Threads REQUIRED)
find_package(VTK 9 REQUIRED COMPONENTS CommonCore CommonDataModel ImagingCore IOLegacy IOImage ImagingGeneral
  FiltersCore FiltersGeneral FiltersGeometry FiltersVerdict IOXML IOPLY IOGeometry)
message(STATUS "VTK ${VTK_VERSION}")

# --- Reference libraries for later tests: located and reported, not required yet.
find_package(CGAL QUIET)
if(CGAL_FOUND)
  message(STATUS "CGAL ${CGAL_VERSION}: found")
else()
  message(STATUS "CGAL: not found")
endif()

# TetGen 1.5 (libtet1.5-dev): sources must #define TETLIBRARY before <tetgen.h>.
find_path(TETGEN_INCLUDE_DIR tetgen.h)
find_library(TETGEN_LIBRARY NAMES tet)
if(TETGEN_INCLUDE_DIR AND TETGEN_LIBRARY)
  set(TETGEN_FOUND TRUE)
  message(STATUS "TetGen: ${TETGEN_LIBRARY} (headers in ${TETGEN_INCLUDE_DIR})")
else()
  set(TETGEN_FOUND FALSE)
  message(STATUS "TetGen: not found")
endif()

# OpenSubdiv 3.5: Debian's OpenSubdivTargets.cmake names static libraries the
# package does not ship, so find_package(OpenSubdiv) fails; locate osdCPU directly.
find_path(OPENSUBDIV_INCLUDE_DIR opensubdiv/version.h)
find_library(OPENSUBDIV_CPU_LIBRARY NAMES osdCPU)
if(OPENSUBDIV_INCLUDE_DIR AND OPENSUBDIV_CPU_LIBRARY)
  set(OPENSUBDIV_FOUND TRUE)
  message(STATUS "OpenSubdiv: ${OPENSUBDIV_CPU_LIBRARY} (headers in ${OPENSUBDIV_INCLUDE_DIR})")
else()
  set(OPENSUBDIV_FOUND FALSE)
  message(STATUS "OpenSubdiv: not found")
endif()

enable_testing()

set(_c_warnings -Wall -Wextra -pedantic)
set(_cxx_warnings -Wall -Wextra -pedantic)
# Scratch directory for files the tests write.
set(TESSERA_TEST_TMP "${CMAKE_CURRENT_BINARY_DIR}/tmp")
file(MAKE_DIRECTORY "${TESSERA_TEST_TMP}")

function(tessera_c_test name)
  add_executable(${name} ${ARGN})
  set_target_properties(${name} PROPERTIES C_STANDARD 11 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF
    NO_SYSTEM_FROM_IMPORTED ON)  # warnings in tessera.h count
  target_compile_options(${name} PRIVATE ${_c_warnings})
endfunction()

function(tessera_cxx_test name)
  add_executable(${name} ${ARGN})
  set_target_properties(${name} PROPERTIES CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON
    CXX_EXTENSIONS OFF)
  target_compile_options(${name} PRIVATE ${_cxx_warnings})
endfunction()

# (a) Trilinear and nearest sampling against vtkImageInterpolator.
tessera_cxx_test(compare_vtk_interpolator compare_vtk_interpolator.cpp)
target_link_libraries(compare_vtk_interpolator PRIVATE Tessera::tessera
  VTK::CommonCore VTK::CommonDataModel VTK::ImagingCore)
add_test(NAME compare_vtk_interpolator COMMAND compare_vtk_interpolator)

# (a2) File interchange with VTK: Tessera's files read by VTK's readers and
# VTK's writer's files read by Tessera, bit-exact.
tessera_cxx_test(compare_vtk_io compare_vtk_io.cpp)
target_link_libraries(compare_vtk_io PRIVATE Tessera::tessera
  VTK::CommonCore VTK::CommonDataModel VTK::IOLegacy VTK::IOImage)
file(MAKE_DIRECTORY "${TESSERA_TEST_TMP}/compare_vtk_io")
add_test(NAME compare_vtk_io COMMAND compare_vtk_io "${TESSERA_TEST_TMP}/compare_vtk_io")

# (b) Error paths of the C ABI, in plain C11.
tessera_c_test(error_paths error_paths.c)
target_link_libraries(error_paths PRIVATE Tessera::tessera Threads::Threads m)
file(MAKE_DIRECTORY "${TESSERA_TEST_TMP}/error_paths")
add_test(NAME error_paths COMMAND error_paths "${TESSERA_TEST_TMP}/error_paths")

# (c) The C++ wrapper. Its header's warnings count: not a system header here,
# and -Werror so a warning in tessera.hpp fails the build.
tessera_cxx_test(cpp_wrapper cpp_wrapper.cpp)
target_link_libraries(cpp_wrapper PRIVATE Tessera::tessera)
set_target_properties(cpp_wrapper PROPERTIES NO_SYSTEM_FROM_IMPORTED ON)
target_compile_options(cpp_wrapper PRIVATE -Werror -Wshadow -Wconversion -Wsign-conversion
  -Wold-style-cast -Wnon-virtual-dtor)
file(MAKE_DIRECTORY "${TESSERA_TEST_TMP}/cpp_wrapper")
add_test(NAME cpp_wrapper COMMAND cpp_wrapper "${TESSERA_TEST_TMP}/cpp_wrapper")

# (d) The same C program linked against the shared and the static library.
tessera_c_test(static_link_shared static_link.c)
target_link_libraries(static_link_shared PRIVATE Tessera::tessera_shared m)
target_compile_definitions(static_link_shared PRIVATE LINKAGE="shared")
add_test(NAME static_link_shared COMMAND static_link_shared)

tessera_c_test(static_link_static static_link.c)
target_link_libraries(static_link_static PRIVATE Tessera::tessera_static m)
target_compile_definitions(static_link_static PRIVATE LINKAGE="static")
add_test(NAME static_link_static COMMAND static_link_static)
# The static build must not need libtessera.so at run time.
add_test(NAME static_link_static_no_dso
  COMMAND ${CMAKE_COMMAND} -DBINARY=$<TARGET_FILE:static_link_static>
          -P ${CMAKE_CURRENT_SOURCE_DIR}/check_no_tessera_dso.cmake)

set_tests_properties(compare_vtk_interpolator compare_vtk_io error_paths cpp_wrapper static_link_shared
  static_link_static static_link_static_no_dso PROPERTIES TIMEOUT 10)

# (e) Curvilinear grids (tessera::CurvilinearGrid) against vtkStructuredGrid,
# vtkStaticCellLocator and vtkHexahedron: location, values, gradients.
tessera_cxx_test(compare_vtk_curvilinear compare_vtk_curvilinear.cpp)
target_link_libraries(compare_vtk_curvilinear PRIVATE Tessera::tessera
  VTK::CommonCore VTK::CommonDataModel)
add_test(NAME compare_vtk_curvilinear COMMAND compare_vtk_curvilinear)
set_tests_properties(compare_vtk_curvilinear PROPERTIES TIMEOUT 30)

# (f) Reconstruction kernels: tricubic Catmull-Rom against vtkImageInterpolator
# (cubic, clamp); the interpolating B-spline against vtkImageBSplineCoefficients
# + vtkImageBSplineInterpolator (mirror); the C ABI's error paths; the C++ wrapper.
tessera_cxx_test(compare_vtk_cubic compare_vtk_cubic.cpp)
target_link_libraries(compare_vtk_cubic PRIVATE Tessera::tessera
  VTK::CommonCore VTK::CommonDataModel VTK::ImagingCore)
add_test(NAME compare_vtk_cubic COMMAND compare_vtk_cubic)

tessera_cxx_test(compare_vtk_bspline compare_vtk_bspline.cpp)
target_link_libraries(compare_vtk_bspline PRIVATE Tessera::tessera
  VTK::CommonCore VTK::CommonDataModel VTK::ImagingCore)
add_test(NAME compare_vtk_bspline COMMAND compare_vtk_bspline)

tessera_c_test(recon_error_paths recon_error_paths.c)
target_link_libraries(recon_error_paths PRIVATE Tessera::tessera Threads::Threads m)
add_test(NAME recon_error_paths COMMAND recon_error_paths)

# Same strict flags as cpp_wrapper: a warning in tessera.hpp fails the build.
tessera_cxx_test(recon_wrapper recon_wrapper.cpp)
target_link_libraries(recon_wrapper PRIVATE Tessera::tessera)
set_target_properties(recon_wrapper PROPERTIES NO_SYSTEM_FROM_IMPORTED ON)
target_compile_options(recon_wrapper PRIVATE -Werror -Wshadow -Wconversion -Wsign-conversion
  -Wold-style-cast -Wnon-virtual-dtor)
add_test(NAME recon_wrapper COMMAND recon_wrapper)

set_tests_properties(compare_vtk_cubic compare_vtk_bspline recon_error_paths recon_wrapper
  PROPERTIES TIMEOUT 30)

# (g) Bilateral filter: the C ABI's error paths and cancellation (plain C11),
# and the C++ wrapper. The reference is Tessera's own brute force (ITK's
# BilateralImageFilter is not part of this suite).
tessera_c_test(bilateral_error_paths bilateral_error_paths.c)
target_link_libraries(bilateral_error_paths PRIVATE Tessera::tessera m)
add_test(NAME bilateral_error_paths COMMAND bilateral_error_paths)

tessera_cxx_test(bilateral_wrapper bilateral_wrapper.cpp)
target_link_libraries(bilateral_wrapper PRIVATE Tessera::tessera)
set_target_properties(bilateral_wrapper PROPERTIES NO_SYSTEM_FROM_IMPORTED ON)
target_compile_options(bilateral_wrapper PRIVATE -Werror -Wshadow -Wconversion -Wsign-conversion
  -Wold-style-cast -Wnon-virtual-dtor)
add_test(NAME bilateral_wrapper COMMAND bilateral_wrapper)

set_tests_properties(bilateral_error_paths bilateral_wrapper PROPERTIES TIMEOUT 30)

# (g) Volume filters: Gaussian against vtkImageGaussianSmooth, central
# differences against vtkImageGradient, VTK-weight Sobel against
# vtkImageSobel3D (through the C++ wrapper); the filter C ABI's error paths
# and cancellation from a C progress callback.
tessera_cxx_test(compare_vtk_filter compare_vtk_filter.cpp)
target_link_libraries(compare_vtk_filter PRIVATE Tessera::tessera
  VTK::CommonCore VTK::CommonDataModel VTK::ImagingGeneral)
add_test(NAME compare_vtk_filter COMMAND compare_vtk_filter)

tessera_c_test(filter_error_paths filter_error_paths.c)
target_link_libraries(filter_error_paths PRIVATE Tessera::tessera m)
add_test(NAME filter_error_paths COMMAND filter_error_paths)

set_tests_properties(compare_vtk_filter filter_error_paths PROPERTIES TIMEOUT 30)

# (h) Tetrahedral meshes: location, interpolation, neighbours and boundary
# against vtkUnstructuredGrid (VTK_TETRA from vtkDataSetTriangleFilter),
# vtkStaticCellLocator, vtkTetra and GetCellNeighbors, on a triangulated image
# and on the real CFD grid fire_ug.vtu from Debian's mayavi2 (skipped, exit 77,
# when absent; ./scripts/test fetches it and sets TSR_REAL_DATA_ROOT); the tet
# C ABI's error paths (plain C11).
tessera_cxx_test(compare_vtk_tet compare_vtk_tet.cpp)
target_link_libraries(compare_vtk_tet PRIVATE Tessera::tessera VTK::CommonCore VTK::CommonDataModel
  VTK::ImagingCore VTK::FiltersGeneral VTK::FiltersGeometry VTK::IOXML)
add_test(NAME compare_vtk_tet_grid COMMAND compare_vtk_tet grid)
add_test(NAME compare_vtk_tet_fire COMMAND compare_vtk_tet fire)
set_tests_properties(compare_vtk_tet_fire PROPERTIES SKIP_RETURN_CODE 77)

tessera_c_test(tet_error_paths tet_error_paths.c)
target_link_libraries(tet_error_paths PRIVATE Tessera::tessera m)
add_test(NAME tet_error_paths COMMAND tet_error_paths)

# tsr_delaunay and tsr_tetmesh_duplicates: failures, 1e-12 .. 1e12 coordinates, duplicates.
tessera_c_test(delaunay_error_paths delaunay_error_paths.c)
target_link_libraries(delaunay_error_paths PRIVATE Tessera::tessera m)
add_test(NAME delaunay_error_paths COMMAND delaunay_error_paths)

# The tet-mesh and Delaunay C ABI at scales from subnormal to 1e300 (issue 22).
tessera_c_test(coordinate_range coordinate_range.c)
target_link_libraries(coordinate_range PRIVATE Tessera::tessera m)
add_test(NAME coordinate_range COMMAND coordinate_range)

# Out of memory under a 4 GB address-space limit the test sets itself:
# TSR_ERROR_OUT_OF_MEMORY, never an abort or TSR_ERROR_INTERNAL (issue 22).
tessera_c_test(out_of_memory out_of_memory.c)
target_link_libraries(out_of_memory PRIVATE Tessera::tessera)
add_test(NAME out_of_memory COMMAND out_of_memory)

# Quality measures against vtkMeshQuality (Verdict) on a Delaunay mesh and a
# triangulated image.
tessera_cxx_test(compare_vtk_quality compare_vtk_quality.cpp)
target_link_libraries(compare_vtk_quality PRIVATE Tessera::tessera VTK::CommonCore
  VTK::CommonDataModel VTK::CommonMath VTK::FiltersCore VTK::FiltersGeneral VTK::FiltersVerdict)
add_test(NAME compare_vtk_quality COMMAND compare_vtk_quality)

set_tests_properties(compare_vtk_tet_grid compare_vtk_tet_fire tet_error_paths delaunay_error_paths
  coordinate_range compare_vtk_quality PROPERTIES TIMEOUT 60)

# (i) Delaunay tetrahedralization (tsr_delaunay) against CGAL's
# Delaunay_triangulation_3 and TetGen's tetrahedralize("Q"): identical tet sets
# on random points and on a real scan in general position (kitten.xyz from
# Debian's libcgal-demo, fetched by ./scripts/test; exit 77 when absent), and
# validity with CGAL's exact predicates on cospherical, duplicated and real
# input. Skipped (exit 77) when CGAL or TetGen is missing.
set(_delaunay_cases random grid sphere duplicates real)
if(CGAL_FOUND AND TETGEN_FOUND)
  tessera_cxx_test(compare_delaunay compare_delaunay.cpp)
  target_include_directories(compare_delaunay PRIVATE ${TETGEN_INCLUDE_DIR})
  target_link_libraries(compare_delaunay PRIVATE Tessera::tessera CGAL::CGAL ${TETGEN_LIBRARY})
  foreach(_case IN LISTS _delaunay_cases)
    add_test(NAME compare_delaunay_${_case} COMMAND compare_delaunay ${_case})
  endforeach()
else()
  if(NOT TARGET skip_missing)
    tessera_c_test(skip_missing skip_missing.c)
  endif()
  foreach(_case IN LISTS _delaunay_cases)
    add_test(NAME compare_delaunay_${_case} COMMAND skip_missing "compare_delaunay needs CGAL and TetGen")
  endforeach()
endif()
foreach(_case IN LISTS _delaunay_cases)
  set_tests_properties(compare_delaunay_${_case} PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 60)
endforeach()

# (j) Surface meshes (tsr_surface_*): the C ABI's error paths (plain C11), the
# C++ wrapper (tessera::Surface: the closed unit cube's topology, area and
# volume, round trips through every format), and file interchange with VTK's
# surface readers and writers (vtkPLYReader/Writer, vtkOBJReader,
# vtkSTLReader/Writer, vtkPolyDataReader/Writer; IOPLY and IOGeometry).
tessera_c_test(surface_error_paths surface_error_paths.c)
target_link_libraries(surface_error_paths PRIVATE Tessera::tessera m)
file(MAKE_DIRECTORY "${TESSERA_TEST_TMP}/surface_error_paths")
add_test(NAME surface_error_paths COMMAND surface_error_paths "${TESSERA_TEST_TMP}/surface_error_paths")

# Same strict flags as cpp_wrapper: a warning in tessera.hpp fails the build.
tessera_cxx_test(surface_wrapper surface_wrapper.cpp)
target_link_libraries(surface_wrapper PRIVATE Tessera::tessera)
set_target_properties(surface_wrapper PROPERTIES NO_SYSTEM_FROM_IMPORTED ON)
target_compile_options(surface_wrapper PRIVATE -Werror -Wshadow -Wconversion -Wsign-conversion
  -Wold-style-cast -Wnon-virtual-dtor)
file(MAKE_DIRECTORY "${TESSERA_TEST_TMP}/surface_wrapper")
add_test(NAME surface_wrapper COMMAND surface_wrapper "${TESSERA_TEST_TMP}/surface_wrapper")

tessera_cxx_test(compare_vtk_surface_io compare_vtk_surface_io.cpp)
target_link_libraries(compare_vtk_surface_io PRIVATE Tessera::tessera VTK::CommonCore
  VTK::CommonDataModel VTK::IOLegacy VTK::IOPLY VTK::IOGeometry VTK::FiltersCore)
file(MAKE_DIRECTORY "${TESSERA_TEST_TMP}/compare_vtk_surface_io")
add_test(NAME compare_vtk_surface_io COMMAND compare_vtk_surface_io
  "${TESSERA_TEST_TMP}/compare_vtk_surface_io")

set_tests_properties(surface_error_paths surface_wrapper compare_vtk_surface_io PROPERTIES TIMEOUT 30)

# (k) Isosurfaces: marching cubes (tsr_isosurface, tsr_isosurface_samples)
# against vtkFlyingEdges3D and vtkMarchingCubes on Marschner–Lobb 64³ and a
# sampled sphere: identical crossed edges and vertex positions (float), triangle
# counts within 1 %, areas within 0.1 %, watertight and manifold surfaces, the
# sphere's O(h²) convergence; the C ABI's error paths (plain C11).
tessera_cxx_test(compare_vtk_isosurface compare_vtk_isosurface.cpp)
target_link_libraries(compare_vtk_isosurface PRIVATE Tessera::tessera VTK::CommonCore
  VTK::CommonDataModel VTK::FiltersCore)
add_test(NAME compare_vtk_isosurface COMMAND compare_vtk_isosurface)
add_test(NAME compare_vtk_isosurface_heart COMMAND compare_vtk_isosurface heart)
set_tests_properties(compare_vtk_isosurface compare_vtk_isosurface_heart PROPERTIES TIMEOUT 120)
set_tests_properties(compare_vtk_isosurface_heart PROPERTIES SKIP_RETURN_CODE 77)
# VTK's marching-cubes table, measured: the probe rebuilds every case's
# triangles from vtkFlyingEdges3D, vtkMarchingCubes and vtkContourFilter (which
# must agree) and checks Tessera's copy (src/contour/vtk_cube_cases.rs) and
# the tie rule (a sample at iso is inside). Run it without an argument to
# print the rows.
tessera_cxx_test(probe_vtk_cube_cases probe_vtk_cube_cases.cpp)
target_link_libraries(probe_vtk_cube_cases PRIVATE VTK::CommonCore VTK::CommonDataModel
  VTK::FiltersCore)
add_test(NAME probe_vtk_cube_cases COMMAND probe_vtk_cube_cases
  "${CMAKE_CURRENT_SOURCE_DIR}/../../src/contour/vtk_cube_cases.rs")
# TSR_AMBIGUOUS_VTK against vtkFlyingEdges3D: equal triangle sets (positions
# and winding, up to order) on Marschner-Lobb, noise with and without ties,
# and the real CT heart at integer and half-integer levels.
tessera_cxx_test(compare_vtk_isosurface_triangles compare_vtk_isosurface_triangles.cpp)
target_link_libraries(compare_vtk_isosurface_triangles PRIVATE Tessera::tessera VTK::CommonCore
  VTK::CommonDataModel VTK::FiltersCore)
add_test(NAME compare_vtk_isosurface_triangles COMMAND compare_vtk_isosurface_triangles)
add_test(NAME compare_vtk_isosurface_triangles_heart COMMAND compare_vtk_isosurface_triangles heart)
set_tests_properties(probe_vtk_cube_cases compare_vtk_isosurface_triangles
  compare_vtk_isosurface_triangles_heart PROPERTIES TIMEOUT 60)
set_tests_properties(compare_vtk_isosurface_triangles_heart PROPERTIES SKIP_RETURN_CODE 77)
# (l) Slice contours (marching squares, tsr_polygon_stack): vertices and
# segments against vtkMarchingSquares and vtkFlyingEdges2D on a sampled
# circle, an annulus and every x-, y- and z-slice of Marschner-Lobb 41^3
# (connectivity differs exactly in the saddles the asymptotic decider joins:
# VTK's fixed tables always separate the above corners; segment directions
# agree with vtkMarchingSquares);
# the C ABI's error paths (plain C11); the C++ wrapper with strict flags.
tessera_cxx_test(compare_vtk_contours compare_vtk_contours.cpp)
target_link_libraries(compare_vtk_contours PRIVATE Tessera::tessera VTK::CommonCore
  VTK::CommonDataModel VTK::FiltersCore)
add_test(NAME compare_vtk_contours COMMAND compare_vtk_contours)

tessera_c_test(contour_error_paths contour_error_paths.c)
target_link_libraries(contour_error_paths PRIVATE Tessera::tessera m)
file(MAKE_DIRECTORY "${TESSERA_TEST_TMP}/contour_error_paths")
add_test(NAME contour_error_paths COMMAND contour_error_paths "${TESSERA_TEST_TMP}/contour_error_paths")

tessera_cxx_test(contour_wrapper contour_wrapper.cpp)
target_link_libraries(contour_wrapper PRIVATE Tessera::tessera)
set_target_properties(contour_wrapper PROPERTIES NO_SYSTEM_FROM_IMPORTED ON)
target_compile_options(contour_wrapper PRIVATE -Werror -Wshadow -Wconversion -Wsign-conversion
  -Wold-style-cast -Wnon-virtual-dtor)
file(MAKE_DIRECTORY "${TESSERA_TEST_TMP}/contour_wrapper")
add_test(NAME contour_wrapper COMMAND contour_wrapper "${TESSERA_TEST_TMP}/contour_wrapper")

# Contour tiling beside vtkVoxelContoursToSurfaceFilter and
# vtkRuledSurfaceFilter on branching stacks (VTK's figures recorded, Tessera's
# checks required).
find_package(VTK 9 REQUIRED COMPONENTS FiltersGeneral FiltersModeling)
tessera_cxx_test(compare_vtk_tiling compare_vtk_tiling.cpp)
target_link_libraries(compare_vtk_tiling PRIVATE Tessera::tessera VTK::CommonCore
  VTK::CommonDataModel VTK::FiltersGeneral VTK::FiltersModeling)
if(TETGEN_FOUND)
  target_include_directories(compare_vtk_tiling PRIVATE ${TETGEN_INCLUDE_DIR})
  target_link_libraries(compare_vtk_tiling PRIVATE ${TETGEN_LIBRARY})
  target_compile_definitions(compare_vtk_tiling PRIVATE TESSERA_HAVE_TETGEN)
endif()
add_test(NAME compare_vtk_tiling COMMAND compare_vtk_tiling)

set_tests_properties(compare_vtk_contours contour_error_paths contour_wrapper PROPERTIES TIMEOUT 60)
# The tets between slices take about a minute on 2 cores.
set_tests_properties(compare_vtk_tiling PROPERTIES TIMEOUT 300)

# Isosurface C ABI: error paths, empty and tiny inputs, NaN holes, carried
# fields (plain C11); the C++ wrapper (tessera::isosurface).
tessera_c_test(isosurface_error_paths isosurface_error_paths.c)
target_link_libraries(isosurface_error_paths PRIVATE Tessera::tessera m)
add_test(NAME isosurface_error_paths COMMAND isosurface_error_paths)
tessera_cxx_test(isosurface_wrapper isosurface_wrapper.cpp)
target_link_libraries(isosurface_wrapper PRIVATE Tessera::tessera)
set_target_properties(isosurface_wrapper PROPERTIES NO_SYSTEM_FROM_IMPORTED ON)
target_compile_options(isosurface_wrapper PRIVATE -Werror -Wshadow -Wconversion -Wsign-conversion
  -Wold-style-cast -Wnon-virtual-dtor)
add_test(NAME isosurface_wrapper COMMAND isosurface_wrapper)
set_tests_properties(isosurface_error_paths isosurface_wrapper PROPERTIES TIMEOUT 30)

# Rendering C ABI: every error path (NULL, zero size, eye = target, NaN
# parameters, bad transfer functions, small capacities; the GPU backend
# gives TSR_OK or TSR_ERROR_NO_DEVICE) in plain C11; the C++ wrapper
# (tessera::Renderer) on Marschner–Lobb with known pixel properties.
tessera_c_test(render_error_paths render_error_paths.c)
target_link_libraries(render_error_paths PRIVATE Tessera::tessera m)
add_test(NAME render_error_paths COMMAND render_error_paths)
tessera_cxx_test(render_wrapper render_wrapper.cpp)
target_link_libraries(render_wrapper PRIVATE Tessera::tessera)
set_target_properties(render_wrapper PROPERTIES NO_SYSTEM_FROM_IMPORTED ON)
target_compile_options(render_wrapper PRIVATE -Werror -Wshadow -Wconversion -Wsign-conversion
  -Wold-style-cast -Wnon-virtual-dtor)
add_test(NAME render_wrapper COMMAND render_wrapper)
set_tests_properties(render_error_paths render_wrapper PROPERTIES TIMEOUT 60)

# (m) Catmull-Clark subdivision: the C ABI's error paths (plain C11), and
# tsr_subdivide_catmark against OpenSubdiv's
# Far::TopologyRefiner and PrimvarRefinerReal<double>, levels 1-4: same
# vertex numbering, positions within 1e-12 of the bounding-box diagonal,
# same faces. Skipped (exit 77) without OpenSubdiv (libosd-dev).
if(OPENSUBDIV_FOUND)
  tessera_cxx_test(compare_osd_catmark compare_osd_catmark.cpp)
  target_include_directories(compare_osd_catmark PRIVATE ${OPENSUBDIV_INCLUDE_DIR})
  target_link_libraries(compare_osd_catmark PRIVATE Tessera::tessera ${OPENSUBDIV_CPU_LIBRARY})
  add_test(NAME compare_osd_catmark COMMAND compare_osd_catmark)
else()
  if(NOT TARGET skip_missing)
    tessera_c_test(skip_missing skip_missing.c)
  endif()
  add_test(NAME compare_osd_catmark COMMAND skip_missing "compare_osd_catmark needs OpenSubdiv")
endif()
set_tests_properties(compare_osd_catmark PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 60)
# (m2) Faces that list a vertex more than once (quads collapsed into
# triangles at a pole, steps back along an edge, one-vertex faces):
# tsr_subdivide_catmark and tsr_subdivide_loop against OpenSubdiv's Far
# under all three boundary rules, levels 1-3: same vertex numbering,
# positions within 1e-12 of the bounding-box diagonal, same faces.
# Skipped (exit 77) without OpenSubdiv (libosd-dev).
if(OPENSUBDIV_FOUND)
  tessera_cxx_test(compare_osd_repeated compare_osd_repeated.cpp)
  target_include_directories(compare_osd_repeated PRIVATE ${OPENSUBDIV_INCLUDE_DIR})
  target_link_libraries(compare_osd_repeated PRIVATE Tessera::tessera ${OPENSUBDIV_CPU_LIBRARY})
  add_test(NAME compare_osd_repeated COMMAND compare_osd_repeated)
else()
  if(NOT TARGET skip_missing)
    tessera_c_test(skip_missing skip_missing.c)
  endif()
  add_test(NAME compare_osd_repeated COMMAND skip_missing "compare_osd_repeated needs OpenSubdiv")
endif()
set_tests_properties(compare_osd_repeated PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 60)
tessera_c_test(subdiv_error_paths subdiv_error_paths.c)
target_link_libraries(subdiv_error_paths PRIVATE Tessera::tessera m)
add_test(NAME subdiv_error_paths COMMAND subdiv_error_paths)
set_tests_properties(subdiv_error_paths PROPERTIES TIMEOUT 30)

# (n) Subdivision glue: the C++ wrapper's subdivision section (refiner RAII,
# subdivide_catmark, tags, options, tag_features, exceptions) on the creased
# cube with exact values, and tsr_subdiv_tag_features' error paths (plain C11).
tessera_cxx_test(subdiv_wrapper subdiv_wrapper.cpp)
target_link_libraries(subdiv_wrapper PRIVATE Tessera::tessera)
set_target_properties(subdiv_wrapper PROPERTIES NO_SYSTEM_FROM_IMPORTED ON)
target_compile_options(subdiv_wrapper PRIVATE -Werror -Wshadow -Wconversion -Wsign-conversion
  -Wold-style-cast -Wnon-virtual-dtor)
add_test(NAME subdiv_wrapper COMMAND subdiv_wrapper)
tessera_c_test(subdiv_features_error_paths subdiv_features_error_paths.c)
target_link_libraries(subdiv_features_error_paths PRIVATE Tessera::tessera m)
add_test(NAME subdiv_features_error_paths COMMAND subdiv_features_error_paths)
set_tests_properties(subdiv_wrapper subdiv_features_error_paths PROPERTIES TIMEOUT 30)
# (o) Curve subdivision and the modified butterfly: the C ABI's error paths
# (plain C11), the C++ wrapper, and tsr_subdivide_butterfly against
# vtkButterflySubdivisionFilter (same numbering; closed meshes within 1e-6
# of the bounding-box diagonal -- VTK writes float -- and, on an open grid,
# each library checked against its own boundary rule; docs/butterfly.md).
find_package(VTK 9 REQUIRED COMPONENTS FiltersModeling)
tessera_c_test(curve_error_paths curve_error_paths.c)
target_link_libraries(curve_error_paths PRIVATE Tessera::tessera m)
add_test(NAME curve_error_paths COMMAND curve_error_paths)
tessera_cxx_test(curve_wrapper curve_wrapper.cpp)
target_link_libraries(curve_wrapper PRIVATE Tessera::tessera)
set_target_properties(curve_wrapper PROPERTIES NO_SYSTEM_FROM_IMPORTED ON)
target_compile_options(curve_wrapper PRIVATE -Werror -Wshadow -Wconversion -Wsign-conversion
  -Wold-style-cast -Wnon-virtual-dtor)
add_test(NAME curve_wrapper COMMAND curve_wrapper)
tessera_cxx_test(compare_vtk_butterfly compare_vtk_butterfly.cpp)
target_link_libraries(compare_vtk_butterfly PRIVATE Tessera::tessera
  VTK::CommonCore VTK::CommonDataModel VTK::FiltersModeling)
add_test(NAME compare_vtk_butterfly COMMAND compare_vtk_butterfly)
set_tests_properties(curve_error_paths curve_wrapper compare_vtk_butterfly PROPERTIES TIMEOUT 60)
# (p) Limit evaluation: the C ABI's error paths (plain C11), and vertex
# limits (Catmark levels 0-3, Loop level 0) and patch evaluation against
# OpenSubdiv's PrimvarRefinerReal<double>::Limit and Far::PatchTable.
# Skipped (exit 77) without OpenSubdiv (libosd-dev).
tessera_c_test(subdiv_limit_error_paths subdiv_limit_error_paths.c)
target_link_libraries(subdiv_limit_error_paths PRIVATE Tessera::tessera m)
add_test(NAME subdiv_limit_error_paths COMMAND subdiv_limit_error_paths)
set_tests_properties(subdiv_limit_error_paths PROPERTIES TIMEOUT 30)
if(OPENSUBDIV_FOUND)
  tessera_cxx_test(compare_osd_limit compare_osd_limit.cpp)
  target_include_directories(compare_osd_limit PRIVATE ${OPENSUBDIV_INCLUDE_DIR})
  target_link_libraries(compare_osd_limit PRIVATE Tessera::tessera ${OPENSUBDIV_CPU_LIBRARY})
  add_test(NAME compare_osd_limit COMMAND compare_osd_limit)
else()
  if(NOT TARGET skip_missing)
    tessera_c_test(skip_missing skip_missing.c)
  endif()
  add_test(NAME compare_osd_limit COMMAND skip_missing "compare_osd_limit needs OpenSubdiv")
endif()
set_tests_properties(compare_osd_limit PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 120)
# Same strict flags as cpp_wrapper: a warning in tessera.hpp fails the build.
tessera_cxx_test(subdiv_limit_wrapper subdiv_limit_wrapper.cpp)
target_link_libraries(subdiv_limit_wrapper PRIVATE Tessera::tessera)
set_target_properties(subdiv_limit_wrapper PROPERTIES NO_SYSTEM_FROM_IMPORTED ON)
target_compile_options(subdiv_limit_wrapper PRIVATE -Werror -Wshadow -Wconversion -Wsign-conversion
  -Wold-style-cast -Wnon-virtual-dtor)
add_test(NAME subdiv_limit_wrapper COMMAND subdiv_limit_wrapper)
set_tests_properties(subdiv_limit_wrapper PROPERTIES TIMEOUT 30)
# (q) Loop subdivision: tsr_subdivide_loop and tsr_subdiv_limit on a Loop
# refiner against OpenSubdiv's Far (SCHEME_LOOP) and Limit, levels 1-4, to
# 1e-12 of the diagonal, same vertex and face order; Loop and Catmull-Clark
# against CGAL's Subdivision_method_3 on closed meshes to 1e-12 (points
# matched order-independently); Loop against vtkLoopSubdivisionFilter to
# 1e-6 (VTK writes float). Skipped (exit 77) without OpenSubdiv or CGAL.
if(OPENSUBDIV_FOUND)
  tessera_cxx_test(compare_osd_loop compare_osd_loop.cpp)
  target_include_directories(compare_osd_loop PRIVATE ${OPENSUBDIV_INCLUDE_DIR})
  target_link_libraries(compare_osd_loop PRIVATE Tessera::tessera ${OPENSUBDIV_CPU_LIBRARY})
  add_test(NAME compare_osd_loop COMMAND compare_osd_loop)
else()
  if(NOT TARGET skip_missing)
    tessera_c_test(skip_missing skip_missing.c)
  endif()
  add_test(NAME compare_osd_loop COMMAND skip_missing "compare_osd_loop needs OpenSubdiv")
endif()
if(CGAL_FOUND)
  tessera_cxx_test(compare_cgal_subdiv compare_cgal_subdiv.cpp)
  target_link_libraries(compare_cgal_subdiv PRIVATE Tessera::tessera CGAL::CGAL)
  add_test(NAME compare_cgal_subdiv COMMAND compare_cgal_subdiv)
else()
  if(NOT TARGET skip_missing)
    tessera_c_test(skip_missing skip_missing.c)
  endif()
  add_test(NAME compare_cgal_subdiv COMMAND skip_missing "compare_cgal_subdiv needs CGAL")
endif()
tessera_cxx_test(compare_vtk_loop compare_vtk_loop.cpp)
target_link_libraries(compare_vtk_loop PRIVATE Tessera::tessera
  VTK::CommonCore VTK::CommonDataModel VTK::FiltersModeling)
add_test(NAME compare_vtk_loop COMMAND compare_vtk_loop)
set_tests_properties(compare_osd_loop compare_cgal_subdiv compare_vtk_loop PROPERTIES
  SKIP_RETURN_CODE 77 TIMEOUT 120)
# (r) Loop limit evaluation: tsr_subdiv_evaluator_create_loop + tsr_subdiv_evaluate
# against OpenSubdiv's Far::PatchTable for SCHEME_LOOP (isolation level 10,
# Gregory-triangle end caps): values within 1e-12 and derivatives within 1e-10
# of the diagonal on LOOP patches, values within 1e-3 on end caps.
# Skipped (exit 77) without OpenSubdiv (libosd-dev).
if(OPENSUBDIV_FOUND)
  tessera_cxx_test(compare_osd_limit_loop compare_osd_limit_loop.cpp)
  target_include_directories(compare_osd_limit_loop PRIVATE ${OPENSUBDIV_INCLUDE_DIR})
  target_link_libraries(compare_osd_limit_loop PRIVATE Tessera::tessera ${OPENSUBDIV_CPU_LIBRARY})
  add_test(NAME compare_osd_limit_loop COMMAND compare_osd_limit_loop)
else()
  if(NOT TARGET skip_missing)
    tessera_c_test(skip_missing skip_missing.c)
  endif()
  add_test(NAME compare_osd_limit_loop COMMAND skip_missing "compare_osd_limit_loop needs OpenSubdiv")
endif()
set_tests_properties(compare_osd_limit_loop PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 120)
# (s) Hexahedral meshes and MLCS: the tsr_hexmesh C ABI's error paths (plain
# C11: NULL and overflowing arguments, bad hexes, inverted and non-manifold
# meshes, bad tags and options, levels overflowing 32-bit indices), and the
# C++ wrapper (tessera::HexMesh) with exact values on a 2x2x2 block.
tessera_c_test(hexmesh_error_paths hexmesh_error_paths.c)
target_link_libraries(hexmesh_error_paths PRIVATE Tessera::tessera m)
file(MAKE_DIRECTORY "${TESSERA_TEST_TMP}/hexmesh_error_paths")
add_test(NAME hexmesh_error_paths COMMAND hexmesh_error_paths "${TESSERA_TEST_TMP}/hexmesh_error_paths")
# Same strict flags as cpp_wrapper: a warning in tessera.hpp fails the build.
tessera_cxx_test(hexmesh_wrapper hexmesh_wrapper.cpp)
target_link_libraries(hexmesh_wrapper PRIVATE Tessera::tessera)
set_target_properties(hexmesh_wrapper PROPERTIES NO_SYSTEM_FROM_IMPORTED ON)
target_compile_options(hexmesh_wrapper PRIVATE -Werror -Wshadow -Wconversion -Wsign-conversion
  -Wold-style-cast -Wnon-virtual-dtor)
file(MAKE_DIRECTORY "${TESSERA_TEST_TMP}/hexmesh_wrapper")
add_test(NAME hexmesh_wrapper COMMAND hexmesh_wrapper "${TESSERA_TEST_TMP}/hexmesh_wrapper")
# MLCS results through VTK: vtkUnstructuredGridReader reads tsr_hexmesh_write_vtk's
# files (8^k cells, all VTK_HEXAHEDRON), vtkMeshQuality's hex Jacobian is positive,
# vtkDataSetSurfaceFilter's boundary equals Tessera's to 1e-12.
tessera_cxx_test(compare_vtk_hex compare_vtk_hex.cpp)
target_link_libraries(compare_vtk_hex PRIVATE Tessera::tessera VTK::CommonCore VTK::CommonDataModel
  VTK::IOLegacy VTK::FiltersGeometry VTK::FiltersVerdict)
file(MAKE_DIRECTORY "${TESSERA_TEST_TMP}/compare_vtk_hex")
add_test(NAME compare_vtk_hex COMMAND compare_vtk_hex "${TESSERA_TEST_TMP}/compare_vtk_hex")
set_tests_properties(hexmesh_error_paths hexmesh_wrapper compare_vtk_hex PROPERTIES TIMEOUT 60)

# Slower runs scale every timeout (./scripts/test runs the ABI tests under
# valgrind with -DTESSERA_TEST_TIMEOUT_SCALE=20).
if(TESSERA_TEST_TIMEOUT_SCALE)
  get_property(_tests DIRECTORY PROPERTY TESTS)
  foreach(_test IN LISTS _tests)
    get_test_property(${_test} TIMEOUT _timeout)
    if(_timeout)
      math(EXPR _timeout "${_timeout} * ${TESSERA_TEST_TIMEOUT_SCALE}")
      set_tests_properties(${_test} PROPERTIES TIMEOUT ${_timeout})
    endif()
  endforeach()
endif()
