# weft C++ example: flatten an OpenMesh mesh through weft.hpp and write a textured OBJ.
#   cmake -S examples/cpp -B build-example -DCMAKE_PREFIX_PATH=<weft install prefix>
#   cmake --build build-example && build-example/weft_flatten_openmesh in.obj out.obj
# Needs weft (find_package(Weft 0.1 CONFIG)) and OpenMesh (Debian: libopenmesh-dev).
cmake_minimum_required(VERSION 3.16)
project(weft_example_cpp LANGUAGES CXX)

if(NOT TARGET Weft::weft)
  find_package(Weft 0.1 CONFIG REQUIRED)
endif()
if(NOT TARGET OpenMeshCore)
  find_package(OpenMesh CONFIG REQUIRED)
endif()

add_executable(weft_flatten_openmesh flatten_openmesh.cpp)
target_compile_features(weft_flatten_openmesh PRIVATE cxx_std_17)
if(DEFINED WEFT_EXAMPLE_WARNINGS)
  target_compile_options(weft_flatten_openmesh PRIVATE ${WEFT_EXAMPLE_WARNINGS})
else()
  target_compile_options(weft_flatten_openmesh PRIVATE -Wall -Wextra)
endif()
target_link_libraries(weft_flatten_openmesh PRIVATE Weft::weft OpenMeshCore)
