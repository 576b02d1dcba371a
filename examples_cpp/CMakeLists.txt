# C++ examples of the Tessera C++ wrapper (tessera.hpp).
#   cmake -S examples_cpp -B build/examples_cpp -DCMAKE_PREFIX_PATH=<tessera prefix>
#   cmake --build build/examples_cpp && ctest --test-dir build/examples_cpp
cmake_minimum_required(VERSION 3.16)
project(TesseraExamplesCpp LANGUAGES CXX)

find_package(Tessera REQUIRED)
enable_testing()

add_executable(sample_grid_cpp sample_grid.cpp)
target_link_libraries(sample_grid_cpp PRIVATE Tessera::tessera)
set_target_properties(sample_grid_cpp PROPERTIES CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON
  CXX_EXTENSIONS OFF
  # Warnings in tessera.hpp count too: do not treat the package's headers as system headers.
  NO_SYSTEM_FROM_IMPORTED ON)
target_compile_options(sample_grid_cpp PRIVATE -Wall -Wextra -pedantic)

add_test(NAME cpp_sample_grid_generated COMMAND sample_grid_cpp)
add_test(NAME cpp_sample_grid_missing_file
  COMMAND ${CMAKE_COMMAND} -DPROGRAM=$<TARGET_FILE:sample_grid_cpp>
          -DARG=${CMAKE_CURRENT_BINARY_DIR}/no-such-volume.nrrd
          -DREGEX=TSR_ERROR_IO.*no-such-volume
          -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_failure.cmake)
# A volume written by teem (unu), when the repository's test data is present.
set(_teem_volume "${CMAKE_CURRENT_SOURCE_DIR}/../tests/data/teem_i16_detached.nhdr")
if(EXISTS "${_teem_volume}")
  add_test(NAME cpp_sample_grid_teem_file COMMAND sample_grid_cpp "${_teem_volume}")
  set_tests_properties(cpp_sample_grid_teem_file PROPERTIES TIMEOUT 10)
endif()
set_tests_properties(cpp_sample_grid_generated cpp_sample_grid_missing_file PROPERTIES TIMEOUT 10)

add_executable(tet_mesh_cpp tet_mesh.cpp)
target_link_libraries(tet_mesh_cpp PRIVATE Tessera::tessera)
set_target_properties(tet_mesh_cpp PROPERTIES CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON
  CXX_EXTENSIONS OFF NO_SYSTEM_FROM_IMPORTED ON)
target_compile_options(tet_mesh_cpp PRIVATE -Wall -Wextra -pedantic)
add_test(NAME cpp_tet_mesh_generated COMMAND tet_mesh_cpp)
add_test(NAME cpp_tet_mesh_bad_file
  COMMAND ${CMAKE_COMMAND} -DPROGRAM=$<TARGET_FILE:tet_mesh_cpp>
          -DARG=${CMAKE_CURRENT_SOURCE_DIR}/CMakeLists.txt
          -DREGEX=TSR_ERROR_INVALID_ARGUMENT
          -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_failure.cmake)
set_tests_properties(cpp_tet_mesh_generated cpp_tet_mesh_bad_file PROPERTIES TIMEOUT 20)

add_executable(delaunay_cpp delaunay.cpp)
target_link_libraries(delaunay_cpp PRIVATE Tessera::tessera)
set_target_properties(delaunay_cpp PROPERTIES CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON
  CXX_EXTENSIONS OFF NO_SYSTEM_FROM_IMPORTED ON)
target_compile_options(delaunay_cpp PRIVATE -Wall -Wextra -pedantic)
add_test(NAME cpp_delaunay_random COMMAND delaunay_cpp)
# Three points: the library's TSR_ERROR_DEGENERATE reaches main's handler.
add_test(NAME cpp_delaunay_too_few_points
  COMMAND ${CMAKE_COMMAND} -DPROGRAM=$<TARGET_FILE:delaunay_cpp> -DARG=3
          -DREGEX=TSR_ERROR_DEGENERATE.*3.points
          -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_failure.cmake)
set_tests_properties(cpp_delaunay_random cpp_delaunay_too_few_points PROPERTIES TIMEOUT 20)

add_executable(subdivide_cpp subdivide.cpp)
target_link_libraries(subdivide_cpp PRIVATE Tessera::tessera)
set_target_properties(subdivide_cpp PROPERTIES CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON
  CXX_EXTENSIONS OFF NO_SYSTEM_FROM_IMPORTED ON)
target_compile_options(subdivide_cpp PRIVATE -Wall -Wextra -pedantic)
add_test(NAME cpp_subdivide_creased_cube COMMAND subdivide_cpp
  ${CMAKE_CURRENT_BINARY_DIR}/creased_cube.obj)
# A crease that is not an edge: the library's message reaches main's handler.
add_test(NAME cpp_subdivide_bad_crease
  COMMAND ${CMAKE_COMMAND} -DPROGRAM=$<TARGET_FILE:subdivide_cpp>
          -DARG=--bad-crease
          -DREGEX=TSR_ERROR_INVALID_ARGUMENT.*crease.*not.an.edge
          -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_failure.cmake)
set_tests_properties(cpp_subdivide_creased_cube cpp_subdivide_bad_crease PROPERTIES TIMEOUT 20)
