# C examples of the Tessera C ABI.
#   cmake -S examples_c -B build/examples_c -DCMAKE_PREFIX_PATH=<tessera prefix>
#   cmake --build build/examples_c && ctest --test-dir build/examples_c
cmake_minimum_required(VERSION 3.16)
project(TesseraExamplesC LANGUAGES C)

find_package(Tessera REQUIRED)
enable_testing()

add_executable(sample_grid sample_grid.c)
target_link_libraries(sample_grid PRIVATE Tessera::tessera m)
set_target_properties(sample_grid PROPERTIES C_STANDARD 11 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF
  # Warnings in tessera.h count too: do not treat the package's headers as system headers.
  NO_SYSTEM_FROM_IMPORTED ON)
target_compile_options(sample_grid PRIVATE -Wall -Wextra -pedantic)

# Generated Marschner-Lobb volume, compared with the analytic signal.
add_test(NAME c_sample_grid_generated COMMAND sample_grid)
# A missing file must make the program report the error and exit nonzero.
add_test(NAME c_sample_grid_missing_file
  COMMAND ${CMAKE_COMMAND} -DPROGRAM=$<TARGET_FILE:sample_grid>
          -DARG=${CMAKE_CURRENT_BINARY_DIR}/no-such-volume.nrrd
          -DREGEX=TSR_ERROR_IO.*no-such-volume
          -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_failure.cmake)
# A volume written by teem (unu), when the repository's test data is present.
set(_teem_volume "${CMAKE_CURRENT_SOURCE_DIR}/../tests/data/teem_i16_detached.nhdr")
if(EXISTS "${_teem_volume}")
  add_test(NAME c_sample_grid_teem_file COMMAND sample_grid "${_teem_volume}")
  set_tests_properties(c_sample_grid_teem_file PROPERTIES TIMEOUT 10)
endif()
set_tests_properties(c_sample_grid_generated c_sample_grid_missing_file PROPERTIES TIMEOUT 10)

add_executable(tet_mesh tet_mesh.c)
target_link_libraries(tet_mesh PRIVATE Tessera::tessera m)
set_target_properties(tet_mesh PROPERTIES C_STANDARD 11 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF
  NO_SYSTEM_FROM_IMPORTED ON)
target_compile_options(tet_mesh PRIVATE -Wall -Wextra -pedantic)
# The Marschner-Lobb volume split into tets; a linear field must be reproduced.
add_test(NAME c_tet_mesh_generated COMMAND tet_mesh)
add_test(NAME c_tet_mesh_missing_file
  COMMAND ${CMAKE_COMMAND} -DPROGRAM=$<TARGET_FILE:tet_mesh>
          -DARG=${CMAKE_CURRENT_BINARY_DIR}/no-such-mesh.ele
          -DREGEX=TSR_ERROR_IO.*no-such-mesh
          -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_failure.cmake)
set_tests_properties(c_tet_mesh_generated c_tet_mesh_missing_file PROPERTIES TIMEOUT 20)
