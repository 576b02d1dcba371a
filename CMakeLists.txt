# Builds the Rust library with cargo and installs it as a CMake package
# (find_package(Tessera) → Tessera::tessera) with a pkg-config file.
#
#   cmake -S . -B build/tessera -DCMAKE_INSTALL_PREFIX=/usr/local
#   cmake --build build/tessera && cmake --install build/tessera
cmake_minimum_required(VERSION 3.16)
project(Tessera VERSION 0.1.0 LANGUAGES C)

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

find_program(CARGO cargo HINTS $ENV{HOME}/.cargo/bin REQUIRED)
set(TESSERA_CARGO_TARGET_DIR "${CMAKE_CURRENT_SOURCE_DIR}/target" CACHE PATH "cargo target directory")
set(_out "${TESSERA_CARGO_TARGET_DIR}/release")

# The C ABI is the tessera-capi crate (crates/tessera-capi); cargo names its
# libraries after the crate, the package installs them as libtessera.
add_custom_target(tessera_cargo ALL
  COMMAND ${CARGO} build --release -p tessera-capi --lib --target-dir "${TESSERA_CARGO_TARGET_DIR}"
  WORKING_DIRECTORY "${CMAKE_CURRENT_SOURCE_DIR}"
  BYPRODUCTS "${_out}/libtessera_capi.so" "${_out}/libtessera_capi.a"
  COMMENT "cargo build --release -p tessera-capi --lib"
  USES_TERMINAL)

install(FILES "${_out}/libtessera_capi.so" DESTINATION ${CMAKE_INSTALL_LIBDIR} RENAME libtessera.so)
install(FILES "${_out}/libtessera_capi.a" DESTINATION ${CMAKE_INSTALL_LIBDIR} RENAME libtessera.a)
install(FILES include/tessera.h bindings/cpp/tessera.hpp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})

configure_package_config_file(cmake/TesseraConfig.cmake.in
  "${CMAKE_CURRENT_BINARY_DIR}/TesseraConfig.cmake"
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/Tessera
  PATH_VARS CMAKE_INSTALL_INCLUDEDIR CMAKE_INSTALL_LIBDIR)
write_basic_package_version_file("${CMAKE_CURRENT_BINARY_DIR}/TesseraConfigVersion.cmake"
  COMPATIBILITY SameMinorVersion)
install(FILES "${CMAKE_CURRENT_BINARY_DIR}/TesseraConfig.cmake"
              "${CMAKE_CURRENT_BINARY_DIR}/TesseraConfigVersion.cmake"
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/Tessera)

configure_file(cmake/tessera.pc.in "${CMAKE_CURRENT_BINARY_DIR}/tessera.pc" @ONLY)
install(FILES "${CMAKE_CURRENT_BINARY_DIR}/tessera.pc" DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
