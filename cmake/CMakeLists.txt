# The CMake project of weft:  cmake -S cmake -B build && cmake --build build && ctest --test-dir build
#
# Builds the Rust library alone through cargo (release, without the CLI's dependencies),
# stages the shared library (Linux: libweft.so.X.Y.Z + soname and dev symlinks; macOS:
# libweft.dylib; Windows: weft.dll + its import library) and the static library, and
# installs them with the headers, WeftConfig.cmake + WeftConfigVersion.cmake
# (find_package(Weft 0.1 CONFIG) -> Weft::weft, Weft::weft_static), weft.pc, weft-static.pc
# and the debugging suppressions (share/weft). Cross builds: -DWEFT_RUST_TARGET=<triple>. WEFT_BUILD_TESTS (ON) adds tests/c (and, with WEFT_BUILD_CPP_TESTS (ON), tests/cpp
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

# The ABI version: 0.MINOR series are ABI-stable (weft.h), so it is 0.MINOR, from 1.0 on MAJOR.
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
# A Rust target triple for cross builds (e.g. x86_64-pc-windows-gnu with a MinGW toolchain
# file); empty = the host. Cargo then writes to <target dir>/<triple>/release.
set(WEFT_RUST_TARGET "" CACHE STRING "Rust target triple to build libweft for (empty: the host)")
option(WEFT_CARGO_OFFLINE "Pass --offline to cargo (vendored or pre-fetched dependencies)" OFF)
# OFF: the cargo feature `parallel` is left out, so libweft has no rayon and starts no thread
# (embedded targets); every call runs on the calling thread, with the same results.
option(WEFT_PARALLEL "Build libweft with its worker pool (the cargo feature parallel)" ON)

set(_cargo_args build --release --lib --no-default-features --manifest-path "${WEFT_ROOT}/Cargo.toml")
if(WEFT_PARALLEL)
  list(APPEND _cargo_args --features parallel)
endif()
set(_cargo_out "${WEFT_CARGO_TARGET_DIR}/release")
if(WEFT_RUST_TARGET)
  list(APPEND _cargo_args --target "${WEFT_RUST_TARGET}")
  set(_cargo_out "${WEFT_CARGO_TARGET_DIR}/${WEFT_RUST_TARGET}/release")
endif()
if(WEFT_CARGO_OFFLINE)
  list(APPEND _cargo_args --offline)
endif()
set(WEFT_STAGE_DIR "${CMAKE_BINARY_DIR}/lib")

# What cargo writes per platform, the names staged and installed, and the system libraries
# a program linking the static library needs (rustc's `--print native-static-libs` for the
# standard library on that target).
if(WIN32)
  set(_shared_built "weft.dll")
  set(_shared_real "weft.dll")
  set(_shared_links "")
  if(MSVC)
    set(_import_built "weft.dll.lib")
    set(_import_name "weft.dll.lib")
    set(_static_built "weft.lib")
    set(_static_name "weft.lib")
  else()
    set(_import_built "libweft.dll.a")
    set(_import_name "libweft.dll.a")
    set(_static_built "libweft.a")
    set(_static_name "libweft.a")
  endif()
  set(WEFT_STATIC_SYSTEM_LIBS kernel32 advapi32 ntdll userenv ws2_32 dbghelp)
  set(_weft_pc_private "-lkernel32 -ladvapi32 -lntdll -luserenv -lws2_32 -ldbghelp")
  set(_weft_pc_private_static "${_weft_pc_private}")
elseif(APPLE)
  # build.rs gives the dylib the install name @rpath/libweft.dylib.
  set(_shared_built "libweft.dylib")
  set(_shared_real "libweft.dylib")
  set(_shared_links "")
  set(_static_built "libweft.a")
  set(_static_name "libweft.a")
  set(WEFT_STATIC_SYSTEM_LIBS "-framework CoreFoundation" iconv System c m)
  set(_weft_pc_private "-framework CoreFoundation -liconv -lSystem -lc -lm")
  set(_weft_pc_private_static "${_weft_pc_private}")
else()
  # The ABI policy (weft.h): 0.MINOR series are ABI-stable, so the soname is libweft.so.0.MINOR;
  # from 1.0 on it is libweft.so.MAJOR. build.rs sets the same soname when linking.
  set(_shared_built "libweft.so")
  set(_shared_real "libweft.so.${PROJECT_VERSION}")
  set(_so_name "libweft.so.${WEFT_SOVERSION}")
  set(_shared_links "${_so_name};libweft.so")
  set(_static_built "libweft.a")
  set(_static_name "libweft.a")
  set(WEFT_STATIC_SYSTEM_LIBS Threads::Threads ${CMAKE_DL_LIBS} m rt util gcc_s)
  # libweft.a into a dynamically linked program needs the shared unwinder (gcc_s); a fully
  # static program (-static) has only the static one (gcc_eh).
  set(_weft_pc_private_static "-lpthread -ldl -lm -lrt -lutil -lgcc_s")
  set(_weft_pc_private "-lpthread -ldl -lm -lrt -lutil -lgcc_eh")
endif()

set(_stage_commands
  COMMAND "${CMAKE_COMMAND}" -E make_directory "${WEFT_STAGE_DIR}"
  COMMAND "${CMAKE_COMMAND}" -E copy_if_different "${_cargo_out}/${_shared_built}" "${WEFT_STAGE_DIR}/${_shared_real}"
  COMMAND "${CMAKE_COMMAND}" -E copy_if_different "${_cargo_out}/${_static_built}" "${WEFT_STAGE_DIR}/${_static_name}")
set(_staged "${WEFT_STAGE_DIR}/${_shared_real}" "${WEFT_STAGE_DIR}/${_static_name}")
if(_so_name)
  list(APPEND _stage_commands
    COMMAND "${CMAKE_COMMAND}" -E create_symlink "${_shared_real}" "${WEFT_STAGE_DIR}/${_so_name}"
    COMMAND "${CMAKE_COMMAND}" -E create_symlink "${_so_name}" "${WEFT_STAGE_DIR}/libweft.so")
  list(APPEND _staged "${WEFT_STAGE_DIR}/${_so_name}" "${WEFT_STAGE_DIR}/libweft.so")
endif()
if(WIN32)
  list(APPEND _stage_commands
    COMMAND "${CMAKE_COMMAND}" -E copy_if_different "${_cargo_out}/${_import_built}" "${WEFT_STAGE_DIR}/${_import_name}")
  list(APPEND _staged "${WEFT_STAGE_DIR}/${_import_name}")
endif()

# The library alone: --no-default-features leaves the command-line tool's dependencies out
# (and, with WEFT_PARALLEL, --features parallel puts the worker pool back).
add_custom_target(weft_cargo ALL
  COMMAND "${CMAKE_COMMAND}" -E env "CARGO_TARGET_DIR=${WEFT_CARGO_TARGET_DIR}" "${WEFT_CARGO}" ${_cargo_args}
  ${_stage_commands}
  BYPRODUCTS ${_staged}
  WORKING_DIRECTORY "${WEFT_ROOT}"
  COMMENT "cargo build --release --lib --no-default-features (weft ${PROJECT_VERSION}, WEFT_PARALLEL=${WEFT_PARALLEL})"
  USES_TERMINAL)

find_package(Threads REQUIRED)

add_library(weft_shared SHARED IMPORTED GLOBAL)
set_target_properties(weft_shared PROPERTIES
  IMPORTED_LOCATION "${WEFT_STAGE_DIR}/${_shared_real}"
  INTERFACE_INCLUDE_DIRECTORIES "${WEFT_ROOT}/include")
if(_so_name)
  set_target_properties(weft_shared PROPERTIES IMPORTED_SONAME "${_so_name}")
endif()
if(WIN32)
  set_target_properties(weft_shared PROPERTIES IMPORTED_IMPLIB "${WEFT_STAGE_DIR}/${_import_name}")
endif()
add_dependencies(weft_shared weft_cargo)
add_library(weft_static STATIC IMPORTED GLOBAL)
set_target_properties(weft_static PROPERTIES
  IMPORTED_LOCATION "${WEFT_STAGE_DIR}/${_static_name}"
  INTERFACE_INCLUDE_DIRECTORIES "${WEFT_ROOT}/include"
  INTERFACE_LINK_LIBRARIES "${WEFT_STATIC_SYSTEM_LIBS}")
add_dependencies(weft_static weft_cargo)
# The same names as the installed package, for projects that add_subdirectory() this one.
add_library(Weft::weft ALIAS weft_shared)
add_library(Weft::weft_static ALIAS weft_static)

# ---- install -------------------------------------------------------------------------
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
if(WIN32)
  # The DLL goes beside the programs, the import and static libraries into lib.
  install(FILES "${WEFT_STAGE_DIR}/${_shared_real}" DESTINATION "${CMAKE_INSTALL_BINDIR}")
  install(FILES "${WEFT_STAGE_DIR}/${_import_name}" "${WEFT_STAGE_DIR}/${_static_name}"
          DESTINATION "${CMAKE_INSTALL_LIBDIR}")
  set(_installed_shared "${CMAKE_INSTALL_BINDIR}/${_shared_real}")
else()
  install(FILES ${_staged} DESTINATION "${CMAKE_INSTALL_LIBDIR}")
  set(_installed_shared "${CMAKE_INSTALL_LIBDIR}/${_shared_real}")
endif()
install(FILES "${WEFT_ROOT}/include/weft.h" "${WEFT_ROOT}/include/weft.hpp" DESTINATION "${CMAKE_INSTALL_INCLUDEDIR}")
# Debugging aids for integrators: valgrind's and ThreadSanitizer's suppressions for the
# worker pool's lazily built, never freed state.
install(FILES "${WEFT_ROOT}/tests/c/valgrind.supp" "${WEFT_ROOT}/tests/c/tsan.supp"
        DESTINATION "${CMAKE_INSTALL_DATADIR}/weft")

# `cmake --install --strip`: the libraries are files cargo built, not CMake targets, so
# install(FILES) does not strip them; this does, when --strip is given.
if(CMAKE_STRIP AND NOT MSVC)
  install(CODE "
    if(CMAKE_INSTALL_DO_STRIP)
      set(_root \"\$ENV{DESTDIR}\${CMAKE_INSTALL_PREFIX}\")
      execute_process(COMMAND \"${CMAKE_STRIP}\" --strip-unneeded \"\${_root}/${_installed_shared}\")
      execute_process(COMMAND \"${CMAKE_STRIP}\" --strip-debug \"\${_root}/${CMAKE_INSTALL_LIBDIR}/${_static_name}\")
    endif()")
endif()

set(WEFT_CONFIG_DIR "${CMAKE_INSTALL_LIBDIR}/cmake/Weft")
set(WEFT_SHARED_FILE "${_shared_real}")
set(WEFT_SHARED_DIR_VAR "WEFT_LIBRARY_DIR")
if(WIN32)
  set(WEFT_SHARED_DIR_VAR "WEFT_BINARY_DIR")
endif()
set(WEFT_IMPORT_FILE "${_import_name}")
set(WEFT_STATIC_FILE "${_static_name}")
set(WEFT_SONAME "${_so_name}")
set(WEFT_STATIC_LIBS_LIST "${WEFT_STATIC_SYSTEM_LIBS}")
set(CMAKE_INSTALL_BINDIR_FOR_CONFIG "${CMAKE_INSTALL_BINDIR}")
configure_package_config_file("${CMAKE_CURRENT_SOURCE_DIR}/WeftConfig.cmake.in"
  "${CMAKE_BINARY_DIR}/WeftConfig.cmake"
  INSTALL_DESTINATION "${WEFT_CONFIG_DIR}"
  PATH_VARS CMAKE_INSTALL_INCLUDEDIR CMAKE_INSTALL_LIBDIR CMAKE_INSTALL_BINDIR_FOR_CONFIG)
# 0.x: only the same MINOR is ABI-compatible (find_package(Weft 0.1) accepts 0.1.z only).
write_basic_package_version_file("${CMAKE_BINARY_DIR}/WeftConfigVersion.cmake"
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES "${CMAKE_BINARY_DIR}/WeftConfig.cmake" "${CMAKE_BINARY_DIR}/WeftConfigVersion.cmake"
        DESTINATION "${WEFT_CONFIG_DIR}")

# weft.pc (the shared library; `--static` adds what a fully static program needs) and
# weft-static.pc (libweft.a into a dynamically linked program). Both find their prefix
# relative to themselves, so the install prefix can be chosen at install time.
file(RELATIVE_PATH WEFT_PC_TO_PREFIX "/p/${CMAKE_INSTALL_LIBDIR}/pkgconfig" "/p")
set(WEFT_PC_PRIVATE_LIBS "${_weft_pc_private}")
set(WEFT_PC_STATIC_LIBS "${_weft_pc_private_static}")
set(WEFT_PC_STATIC_FILE "${_static_name}")
configure_file("${CMAKE_CURRENT_SOURCE_DIR}/weft.pc.in" "${CMAKE_BINARY_DIR}/weft.pc" @ONLY)
configure_file("${CMAKE_CURRENT_SOURCE_DIR}/weft-static.pc.in" "${CMAKE_BINARY_DIR}/weft-static.pc" @ONLY)
install(FILES "${CMAKE_BINARY_DIR}/weft.pc" "${CMAKE_BINARY_DIR}/weft-static.pc"
        DESTINATION "${CMAKE_INSTALL_LIBDIR}/pkgconfig")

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
