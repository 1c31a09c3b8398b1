# The CMake project of weft:  cmake -S cmake -B build && cmake --build build && ctest --test-dir build
#
# Builds the Rust library through cargo (release), stages libweft.so.X.Y.Z (+ soname and
# dev symlinks) and libweft.a, and installs them with the headers, WeftConfig.cmake +
# WeftConfigVersion.cmake (find_package(Weft 0.1 CONFIG) -> Weft::weft, Weft::weft_static)
# and weft.pc. WEFT_BUILD_TESTS (ON) adds tests/c (and, with WEFT_BUILD_CPP_TESTS (ON), tests/cpp
# when present) to ctest.
cmake_minimum_required(VERSION 3.16)

get_filename_component(WEFT_ROOT "${CMAKE_CURRENT_SOURCE_DIR}/.." ABSOLUTE)
file(READ "${WEFT_ROOT}/Cargo.toml" _weft_cargo_toml)
if(NOT _weft_cargo_toml MATCHES "\\[package\\][^[]*\nversion = \"([0-9]+)\\.([0-9]+)\\.([0-9]+)\"")
  message(FATAL_ERROR "no package version found in ${WEFT_ROOT}/Cargo.toml")
endif()
set(_weft_version "${CMAKE_MATCH_1}.${CMAKE_MATCH_2}.${CMAKE_MATCH_3}")
project(Weft VERSION ${_weft_version} DESCRIPTION "Chebyshev-net flattening of triangle meshes" LANGUAGES C CXX)

option(WEFT_BUILD_TESTS "Build the C/C++ tests and add them to ctest" ON)
option(WEFT_BUILD_EXAMPLES "Build examples/c" ON)
option(WEFT_BUILD_CPP_TESTS "With WEFT_BUILD_TESTS, also add tests/cpp (OpenMesh + CGAL) when present" ON)

# The ABI policy (weft.h): 0.MINOR series are ABI-stable, so the soname is libweft.so.0.MINOR;
# from 1.0 on it is libweft.so.MAJOR. build.rs sets the same soname when linking.
if(PROJECT_VERSION_MAJOR EQUAL 0)
  set(WEFT_SOVERSION "0.${PROJECT_VERSION_MINOR}")
else()
  set(WEFT_SOVERSION "${PROJECT_VERSION_MAJOR}")
endif()

find_program(WEFT_CARGO cargo HINTS "$ENV{CARGO_HOME}/bin" "$ENV{HOME}/.cargo/bin")
if(NOT WEFT_CARGO)
  message(FATAL_ERROR "cargo not found: install Rust (https://rustup.rs) or set WEFT_CARGO")
endif()
set(_weft_default_target "$ENV{CARGO_TARGET_DIR}")
if(NOT _weft_default_target)
  set(_weft_default_target "${WEFT_ROOT}/target")
endif()
set(WEFT_CARGO_TARGET_DIR "${_weft_default_target}" CACHE PATH
    "cargo target directory (defaults to $CARGO_TARGET_DIR or <repo>/target, so an existing release build is reused)")

set(_cargo_out "${WEFT_CARGO_TARGET_DIR}/release")
set(WEFT_STAGE_DIR "${CMAKE_BINARY_DIR}/lib")
set(_so_real "libweft.so.${PROJECT_VERSION}")
set(_so_name "libweft.so.${WEFT_SOVERSION}")
add_custom_target(weft_cargo ALL
  COMMAND "${CMAKE_COMMAND}" -E env "CARGO_TARGET_DIR=${WEFT_CARGO_TARGET_DIR}"
          "${WEFT_CARGO}" build --release --lib --manifest-path "${WEFT_ROOT}/Cargo.toml"
  COMMAND "${CMAKE_COMMAND}" -E make_directory "${WEFT_STAGE_DIR}"
  COMMAND "${CMAKE_COMMAND}" -E copy_if_different "${_cargo_out}/libweft.so" "${WEFT_STAGE_DIR}/${_so_real}"
  COMMAND "${CMAKE_COMMAND}" -E create_symlink "${_so_real}" "${WEFT_STAGE_DIR}/${_so_name}"
  COMMAND "${CMAKE_COMMAND}" -E create_symlink "${_so_name}" "${WEFT_STAGE_DIR}/libweft.so"
  COMMAND "${CMAKE_COMMAND}" -E copy_if_different "${_cargo_out}/libweft.a" "${WEFT_STAGE_DIR}/libweft.a"
  BYPRODUCTS "${WEFT_STAGE_DIR}/${_so_real}" "${WEFT_STAGE_DIR}/${_so_name}" "${WEFT_STAGE_DIR}/libweft.so"
             "${WEFT_STAGE_DIR}/libweft.a"
  WORKING_DIRECTORY "${WEFT_ROOT}"
  COMMENT "cargo build --release --lib (weft ${PROJECT_VERSION})"
  USES_TERMINAL)

find_package(Threads REQUIRED)
# What the Rust static library needs from the system (cargo's native-static-libs on Linux).
set(WEFT_STATIC_SYSTEM_LIBS Threads::Threads ${CMAKE_DL_LIBS} m rt util gcc_s)
string(REPLACE ";" " -l" _weft_pc_private "-lpthread;dl;m;rt;util;gcc_s")

add_library(weft_shared SHARED IMPORTED GLOBAL)
set_target_properties(weft_shared PROPERTIES
  IMPORTED_LOCATION "${WEFT_STAGE_DIR}/${_so_real}"
  IMPORTED_SONAME "${_so_name}"
  INTERFACE_INCLUDE_DIRECTORIES "${WEFT_ROOT}/include")
add_dependencies(weft_shared weft_cargo)
add_library(weft_static STATIC IMPORTED GLOBAL)
set_target_properties(weft_static PROPERTIES
  IMPORTED_LOCATION "${WEFT_STAGE_DIR}/libweft.a"
  INTERFACE_INCLUDE_DIRECTORIES "${WEFT_ROOT}/include"
  INTERFACE_LINK_LIBRARIES "${WEFT_STATIC_SYSTEM_LIBS}")
add_dependencies(weft_static weft_cargo)
# The same names as the installed package, for projects that add_subdirectory() this one.
add_library(Weft::weft ALIAS weft_shared)
add_library(Weft::weft_static ALIAS weft_static)

# ---- install -------------------------------------------------------------------------
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
install(FILES "${WEFT_STAGE_DIR}/${_so_real}" "${WEFT_STAGE_DIR}/${_so_name}" "${WEFT_STAGE_DIR}/libweft.so"
              "${WEFT_STAGE_DIR}/libweft.a"
        DESTINATION "${CMAKE_INSTALL_LIBDIR}")
install(FILES "${WEFT_ROOT}/include/weft.h" "${WEFT_ROOT}/include/weft.hpp" DESTINATION "${CMAKE_INSTALL_INCLUDEDIR}")

set(WEFT_CONFIG_DIR "${CMAKE_INSTALL_LIBDIR}/cmake/Weft")
configure_package_config_file("${CMAKE_CURRENT_SOURCE_DIR}/WeftConfig.cmake.in"
  "${CMAKE_BINARY_DIR}/WeftConfig.cmake"
  INSTALL_DESTINATION "${WEFT_CONFIG_DIR}"
  PATH_VARS CMAKE_INSTALL_INCLUDEDIR CMAKE_INSTALL_LIBDIR)
# 0.x: only the same MINOR is ABI-compatible (find_package(Weft 0.1) accepts 0.1.z only).
write_basic_package_version_file("${CMAKE_BINARY_DIR}/WeftConfigVersion.cmake"
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES "${CMAKE_BINARY_DIR}/WeftConfig.cmake" "${CMAKE_BINARY_DIR}/WeftConfigVersion.cmake"
        DESTINATION "${WEFT_CONFIG_DIR}")

# weft.pc finds its prefix relative to itself, so the install prefix can be chosen at install time.
file(RELATIVE_PATH WEFT_PC_TO_PREFIX "/p/${CMAKE_INSTALL_LIBDIR}/pkgconfig" "/p")
set(WEFT_PC_PRIVATE_LIBS "${_weft_pc_private}")
configure_file("${CMAKE_CURRENT_SOURCE_DIR}/weft.pc.in" "${CMAKE_BINARY_DIR}/weft.pc" @ONLY)
install(FILES "${CMAKE_BINARY_DIR}/weft.pc" DESTINATION "${CMAKE_INSTALL_LIBDIR}/pkgconfig")

# ---- examples and tests ---------------------------------------------------------------
if(WEFT_BUILD_EXAMPLES)
  add_subdirectory("${WEFT_ROOT}/examples/c" "${CMAKE_BINARY_DIR}/examples/c")
endif()
if(WEFT_BUILD_TESTS)
  enable_testing()
  add_subdirectory("${WEFT_ROOT}/tests/c" "${CMAKE_BINARY_DIR}/tests/c")
  if(WEFT_BUILD_CPP_TESTS AND EXISTS "${WEFT_ROOT}/tests/cpp/CMakeLists.txt")
    add_subdirectory("${WEFT_ROOT}/tests/cpp" "${CMAKE_BINARY_DIR}/tests/cpp")
  endif()
endif()
