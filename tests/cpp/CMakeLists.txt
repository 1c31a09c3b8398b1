# weft's C++ tests against OpenMesh and CGAL (ctest).
#
# Two ways in:
#  * from the weft CMake project (cmake/CMakeLists.txt: add_subdirectory(../tests/cpp ...)),
#    where the target Weft::weft (or weft) already exists;
#  * standalone, against a built library:
#      cmake -S tests/cpp -B build-cpp -DWEFT_INCLUDE_DIR=<repo>/include \
#            -DWEFT_LIBRARY=<target>/release/libweft.so
#    (or with neither, an installed package found by find_package(Weft 0.1 CONFIG)).
# Needs the Debian packages libcgal-dev libopenmesh-dev libeigen3-dev (tests/cpp/run.sh
# installs them).
cmake_minimum_required(VERSION 3.16)
project(weft_cpp_tests LANGUAGES CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  # CGAL is unusably slow without optimisation; -O2 also keeps compile times moderate.
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
option(WEFT_CPP_WERROR "Treat warnings in the test and example sources as errors" ON)

# ---- weft ----
if(TARGET Weft::weft)
  # provided by the weft CMake project or an earlier find_package
elseif(TARGET weft)
  add_library(Weft::weft INTERFACE IMPORTED)
  target_link_libraries(Weft::weft INTERFACE weft)
else()
  set(WEFT_INCLUDE_DIR "" CACHE PATH "Folder holding weft.h and weft.hpp (standalone mode)")
  set(WEFT_LIBRARY "" CACHE FILEPATH "libweft.so or libweft.a (standalone mode)")
  if(WEFT_INCLUDE_DIR AND WEFT_LIBRARY)
    if(NOT EXISTS "${WEFT_INCLUDE_DIR}/weft.hpp" OR NOT EXISTS "${WEFT_LIBRARY}")
      message(FATAL_ERROR "WEFT_INCLUDE_DIR (${WEFT_INCLUDE_DIR}) must hold weft.hpp and WEFT_LIBRARY (${WEFT_LIBRARY}) must exist")
    endif()
    set(_weft_location "${WEFT_LIBRARY}")
    if(WEFT_LIBRARY MATCHES "\\.so$")
      # cargo leaves libweft.so, whose SONAME (libweft.so.0.MINOR) is what the loader looks
      # for: link through a symlink of that name in the build tree (its folder goes in the rpath).
      execute_process(COMMAND readelf -d "${WEFT_LIBRARY}" OUTPUT_VARIABLE _weft_dyn ERROR_QUIET)
      if(_weft_dyn MATCHES "soname: \\[([^]]+)\\]")
        set(_weft_soname "${CMAKE_MATCH_1}")
        get_filename_component(_weft_real "${WEFT_LIBRARY}" REALPATH)
        file(MAKE_DIRECTORY "${CMAKE_CURRENT_BINARY_DIR}/weft-lib")
        file(CREATE_LINK "${_weft_real}" "${CMAKE_CURRENT_BINARY_DIR}/weft-lib/${_weft_soname}" SYMBOLIC)
        set(_weft_location "${CMAKE_CURRENT_BINARY_DIR}/weft-lib/${_weft_soname}")
      endif()
    endif()
    add_library(Weft::weft UNKNOWN IMPORTED)
    set_target_properties(Weft::weft PROPERTIES
      IMPORTED_LOCATION "${_weft_location}"
      INTERFACE_INCLUDE_DIRECTORIES "${WEFT_INCLUDE_DIR}")
    if(WEFT_LIBRARY MATCHES "\\.a$")
      # a Rust staticlib needs the C runtime libraries it was linked against
      find_package(Threads REQUIRED)
      target_link_libraries(Weft::weft INTERFACE Threads::Threads ${CMAKE_DL_LIBS} m rt util gcc_s)
    endif()
  else()
    find_package(Weft 0.1 CONFIG REQUIRED)
  endif()
endif()

# ---- OpenMesh, CGAL, Eigen ----
# Standalone they are required; inside the weft project (whose C tests do not need them) a
# missing one skips tests/cpp with a warning instead of failing the whole configure.
if(PROJECT_IS_TOP_LEVEL OR CMAKE_SOURCE_DIR STREQUAL CMAKE_CURRENT_SOURCE_DIR)
  set(_weft_cpp_required REQUIRED)
else()
  set(_weft_cpp_required)
endif()
if(NOT TARGET OpenMeshCore)
  find_package(OpenMesh CONFIG ${_weft_cpp_required})  # CGAL's own FindOpenMesh fails on Debian
endif()
find_package(CGAL QUIET ${_weft_cpp_required})
find_package(Eigen3 3.1.0 QUIET ${_weft_cpp_required})
if(EIGEN3_FOUND)
  include(CGAL_Eigen3_support)
endif()
if(NOT TARGET OpenMeshCore OR NOT TARGET CGAL::CGAL OR NOT TARGET CGAL::Eigen3_support)
  set(_weft_cpp_msg "tests/cpp needs OpenMesh, CGAL and Eigen3 (Debian: libopenmesh-dev libcgal-dev libeigen3-dev; tests/cpp/run.sh installs them)")
  if(_weft_cpp_required)
    message(FATAL_ERROR "${_weft_cpp_msg}")
  endif()
  message(WARNING "${_weft_cpp_msg}: skipping tests/cpp")
  return()
endif()

# -Wno-maybe-uninitialized: OpenMesh's VectorT default constructor leaves its values
# uninitialised on purpose, and GCC 12 reports that (inside std::allocator) wherever an
# OpenMesh property grows. Everything else in -Wall -Wextra stays an error, CGAL included.
set(WEFT_CPP_WARNINGS -Wall -Wextra -Wno-maybe-uninitialized)
if(WEFT_CPP_WERROR)
  list(APPEND WEFT_CPP_WARNINGS -Werror)
endif()

# Three translation units; only cgal_methods.cpp includes CGAL (it dominates the build).
add_executable(weft_cpp_tests tests.cpp meshes.cpp cgal_methods.cpp)
target_compile_features(weft_cpp_tests PRIVATE cxx_std_17)
target_compile_options(weft_cpp_tests PRIVATE ${WEFT_CPP_WARNINGS})
target_link_libraries(weft_cpp_tests PRIVATE Weft::weft OpenMeshCore CGAL::CGAL CGAL::Eigen3_support)

# ---- the C++ example (examples/cpp), built and run as a test ----
get_filename_component(WEFT_REPO_ROOT "${CMAKE_CURRENT_SOURCE_DIR}/../.." ABSOLUTE)
set(WEFT_EXAMPLES_CPP "${WEFT_REPO_ROOT}/examples/cpp")
if(EXISTS "${WEFT_EXAMPLES_CPP}/CMakeLists.txt")
  set(WEFT_EXAMPLE_WARNINGS ${WEFT_CPP_WARNINGS})
  add_subdirectory("${WEFT_EXAMPLES_CPP}" "${CMAKE_CURRENT_BINARY_DIR}/examples-cpp")
endif()

# ---- tests ----
enable_testing()
set(WEFT_SHARED_MESHES "${WEFT_REPO_ROOT}/../shared/meshes" CACHE PATH
    "Benchmark meshes (not in the repository); compare_shared is skipped when absent")
set(_dir "${CMAKE_CURRENT_BINARY_DIR}/meshes")

add_test(NAME weft_cpp.generate COMMAND weft_cpp_tests generate "${_dir}")
set_tests_properties(weft_cpp.generate PROPERTIES FIXTURES_SETUP weft_cpp_meshes)
add_test(NAME weft_cpp.openmesh_io COMMAND weft_cpp_tests openmesh_io "${_dir}")
add_test(NAME weft_cpp.lscm_uniform COMMAND weft_cpp_tests lscm_uniform)
add_test(NAME weft_cpp.lscm_weighting COMMAND weft_cpp_tests lscm_weighting)
add_test(NAME weft_cpp.compare_generated COMMAND weft_cpp_tests compare_generated)
add_test(NAME weft_cpp.compare_shared COMMAND weft_cpp_tests compare_shared "${WEFT_SHARED_MESHES}")
set_tests_properties(weft_cpp.openmesh_io PROPERTIES FIXTURES_REQUIRED weft_cpp_meshes)
set_tests_properties(weft_cpp.compare_shared PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600)
set_tests_properties(weft_cpp.compare_generated weft_cpp.lscm_uniform weft_cpp.lscm_weighting PROPERTIES TIMEOUT 300)
# The comparison tables land here (run.sh prints them).
# They time weft against CGAL: run them alone.
set_tests_properties(weft_cpp.compare_generated weft_cpp.compare_shared PROPERTIES
  WORKING_DIRECTORY "${CMAKE_CURRENT_BINARY_DIR}" RUN_SERIAL TRUE)

if(TARGET weft_flatten_openmesh)
  add_test(NAME weft_cpp.example COMMAND weft_flatten_openmesh "${_dir}/noisy_hemisphere.obj" "${_dir}/noisy_hemisphere_textured.obj")
  set_tests_properties(weft_cpp.example PROPERTIES FIXTURES_REQUIRED weft_cpp_meshes FIXTURES_SETUP weft_cpp_example)
  add_test(NAME weft_cpp.example_output COMMAND weft_cpp_tests check_textured "${_dir}/noisy_hemisphere_textured.obj" 0.05)
  set_tests_properties(weft_cpp.example_output PROPERTIES FIXTURES_REQUIRED "weft_cpp_meshes;weft_cpp_example")
endif()
