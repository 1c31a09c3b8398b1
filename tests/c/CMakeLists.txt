# C/C++ tests of the C API, added by cmake/CMakeLists.txt when WEFT_BUILD_TESTS is ON.
set(WEFT_WARNINGS -Wall -Wextra -Werror -pedantic)

function(weft_c_program name)
  cmake_parse_arguments(arg "" "" "SOURCES;LIBS;FLAGS" ${ARGN})
  add_executable(${name} ${arg_SOURCES})
  target_link_libraries(${name} PRIVATE ${arg_LIBS} Threads::Threads m)
  target_compile_options(${name} PRIVATE ${WEFT_WARNINGS} ${arg_FLAGS})
  target_link_options(${name} PRIVATE ${arg_FLAGS})
  target_compile_definitions(${name} PRIVATE _POSIX_C_SOURCE=200809L)
  target_include_directories(${name} PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}")
  set_target_properties(${name} PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF
                                           CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON CXX_EXTENSIONS OFF)
endfunction()

option(WEFT_TEST_SANITIZERS "Build and run the C tests under AddressSanitizer + UBSan" ON)
set(WEFT_SANITIZE_FLAGS -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
set(WEFT_SANITIZE_ENV "ASAN_OPTIONS=detect_leaks=1:abort_on_error=0:halt_on_error=1;UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1")
find_program(WEFT_VALGRIND valgrind)
if(NOT WEFT_VALGRIND)
  message(WARNING "valgrind not found: the *_valgrind tests are not added")
endif()

# weft_c_test(<test> <program> SOURCE <file> [ARGS <arg>...] [SANITIZED] [VALGRIND]
#             [VALGRIND_ARGS <arg>...])
# The test <test> runs <program> (built from SOURCE against the static library) with ARGS.
# SANITIZED adds <test>_asan_ubsan, the same built as <program>_asan under ASan + UBSan
# (when WEFT_TEST_SANITIZERS is ON); VALGRIND adds <test>_valgrind, the plain program under
# memcheck with VALGRIND_ARGS (default ARGS), leaks counted as errors.
function(weft_c_test test program)
  cmake_parse_arguments(arg "SANITIZED;VALGRIND" "SOURCE" "ARGS;VALGRIND_ARGS" ${ARGN})
  weft_c_program(${program} SOURCES ${arg_SOURCE} LIBS Weft::weft_static)
  add_test(NAME ${test} COMMAND ${program} ${arg_ARGS})
  if(arg_SANITIZED AND WEFT_TEST_SANITIZERS)
    weft_c_program(${program}_asan SOURCES ${arg_SOURCE} LIBS Weft::weft_static FLAGS ${WEFT_SANITIZE_FLAGS})
    add_test(NAME ${test}_asan_ubsan COMMAND ${program}_asan ${arg_ARGS})
    set_tests_properties(${test}_asan_ubsan PROPERTIES ENVIRONMENT "${WEFT_SANITIZE_ENV}")
  endif()
  if(arg_VALGRIND AND WEFT_VALGRIND)
    if(NOT DEFINED arg_VALGRIND_ARGS)
      set(arg_VALGRIND_ARGS ${arg_ARGS})
    endif()
    add_test(NAME ${test}_valgrind
             COMMAND "${WEFT_VALGRIND}" --leak-check=full --error-exitcode=1 --errors-for-leak-kinds=definite,possible
                     "--suppressions=${CMAKE_CURRENT_SOURCE_DIR}/valgrind.supp"
                     --quiet $<TARGET_FILE:${program}> ${arg_VALGRIND_ARGS})
  endif()
endfunction()

# The header compiles alone and twice-included as C99 and C++17 (a build failure otherwise);
# weft.hpp in more standards and modes below.
add_library(weft_header_check OBJECT header_c99.c header_cxx17.cpp)
target_include_directories(weft_header_check PRIVATE "${WEFT_ROOT}/include")
target_compile_options(weft_header_check PRIVATE ${WEFT_WARNINGS})
set_target_properties(weft_header_check PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF
                                                   CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON CXX_EXTENSIONS OFF)

# The whole C API (the valgrind run with --quick: the smaller meshes only).
weft_c_test(c_api weft_c_tests SOURCE test_weft.c SANITIZED VALGRIND VALGRIND_ARGS --quick)
# The same tests against the shared library of the build tree.
weft_c_program(weft_c_tests_shared SOURCES test_weft.c LIBS Weft::weft)
add_test(NAME c_api_shared COMMAND weft_c_tests_shared)

weft_c_program(weft_hpp_tests SOURCES test_hpp.cpp LIBS Weft::weft_static)
add_test(NAME cpp_wrapper COMMAND weft_hpp_tests)

# weft.hpp alone compiles as C++14, 17 and 20, and without exceptions (-fno-exceptions, or
# WEFT_HPP_NO_EXCEPTIONS with them), with the warnings of WEFT_WARNINGS as errors.
foreach(_variant cxx14 cxx20 cxx17_noexcept cxx17_result)
  add_library(weft_header_${_variant} OBJECT header_cxx17.cpp)
  target_include_directories(weft_header_${_variant} PRIVATE "${WEFT_ROOT}/include")
  target_compile_options(weft_header_${_variant} PRIVATE ${WEFT_WARNINGS})
  string(REGEX MATCH "[0-9]+" _std "${_variant}")
  set_target_properties(weft_header_${_variant} PROPERTIES CXX_STANDARD ${_std} CXX_STANDARD_REQUIRED ON
                                                           CXX_EXTENSIONS OFF)
endforeach()
target_compile_options(weft_header_cxx17_noexcept PRIVATE -fno-exceptions)
target_compile_definitions(weft_header_cxx17_result PRIVATE WEFT_HPP_NO_EXCEPTIONS)
# The same with clang, whichever compiler builds the rest (run.sh installs clang).
find_program(WEFT_CLANGXX NAMES clang++)
if(WEFT_CLANGXX)
  foreach(_std 14 17 20)
    foreach(_mode exceptions noexcept result)
      set(_flags "")
      if(_mode STREQUAL "noexcept")
        set(_flags -fno-exceptions)
      elseif(_mode STREQUAL "result")
        set(_flags -DWEFT_HPP_NO_EXCEPTIONS)
      endif()
      add_test(NAME cpp_header_clang_cxx${_std}_${_mode}
               COMMAND "${WEFT_CLANGXX}" -std=c++${_std} ${WEFT_WARNINGS} ${_flags} -fsyntax-only
                       -I "${WEFT_ROOT}/include" "${CMAKE_CURRENT_SOURCE_DIR}/header_cxx17.cpp")
    endforeach()
  endforeach()
else()
  message(WARNING "clang++ not found: weft.hpp is compiled with ${CMAKE_CXX_COMPILER_ID} only")
endif()

# Every capability through weft.hpp alone, with exceptions (as C++20, std::span arguments
# included) and with -fno-exceptions (as C++14, through weft::result), under ASan + UBSan.
# The argument is a folder for the OBJ file of the cut test.
set(_hpp_all_sanitize "")
if(WEFT_TEST_SANITIZERS)
  set(_hpp_all_sanitize ${WEFT_SANITIZE_FLAGS})
endif()
weft_c_program(weft_hpp_all SOURCES test_hpp_all.cpp LIBS Weft::weft_static FLAGS ${_hpp_all_sanitize})
set_target_properties(weft_hpp_all PROPERTIES CXX_STANDARD 20)
add_test(NAME cpp_wrapper_all COMMAND weft_hpp_all "${CMAKE_CURRENT_BINARY_DIR}")
weft_c_program(weft_hpp_all_noexcept SOURCES test_hpp_all.cpp LIBS Weft::weft_static
               FLAGS -fno-exceptions ${_hpp_all_sanitize})
set_target_properties(weft_hpp_all_noexcept PROPERTIES CXX_STANDARD 14)
add_test(NAME cpp_wrapper_all_noexcept COMMAND weft_hpp_all_noexcept "${CMAKE_CURRENT_BINARY_DIR}")
set_tests_properties(cpp_wrapper_all cpp_wrapper_all_noexcept PROPERTIES ENVIRONMENT "${WEFT_SANITIZE_ENV}")

# A weft_* function of weft.h that weft.hpp does not use fails this, unless hpp_unwrapped.txt
# lists it with its reason.
add_test(NAME cpp_wrapper_coverage
         COMMAND "${CMAKE_COMMAND}" "-DHEADER=${WEFT_ROOT}/include/weft.h" "-DHPP=${WEFT_ROOT}/include/weft.hpp"
                 "-DALLOW=${CMAKE_CURRENT_SOURCE_DIR}/hpp_unwrapped.txt" -P "${CMAKE_CURRENT_SOURCE_DIR}/hpp_coverage.cmake")


# The bad-input catalogue through the C API.
weft_c_test(c_bad_inputs weft_c_bad_inputs SOURCE test_bad_inputs.c ARGS "${CMAKE_CURRENT_BINARY_DIR}"
            SANITIZED VALGRIND)

# The getter protocol walked for every getter (NULL/0, short, exact, long buffers) and the
# checks of input counts before reads.
weft_c_test(c_getters weft_c_getters SOURCE test_getters.c SANITIZED VALGRIND)

# weft_mesh_new_ex: float / uint16 / strided host buffers, bit-identical to weft_mesh_new.
weft_c_test(c_mesh_desc weft_c_mesh_desc SOURCE test_mesh_desc.c SANITIZED)

# Out of memory under RLIMIT_AS is WEFT_ERR_OUT_OF_MEMORY in a child that then exits
# normally (plain only: the sanitizers reserve address space of their own).
if(CMAKE_SYSTEM_NAME STREQUAL "Linux")
  weft_c_test(c_out_of_memory weft_c_oom SOURCE test_oom.c)
endif()

# The garment handle: a two-piece tube solved with matched seams, and its bad input.
weft_c_test(c_garment weft_c_garment SOURCE test_garment.c SANITIZED VALGRIND)

# Pattern output from C: SVG and DXF (plain, ASTM, OpenSCAD) and OBJ to files and buffers,
# the outline, the seam allowance and the boundary report.
weft_c_test(c_export weft_c_export SOURCE test_export.c ARGS "${CMAKE_CURRENT_BINARY_DIR}" SANITIZED)

# fork(): a child (and a grandchild) of a process that already used weft computes the same
# results, bit for bit, instead of hanging (each child is stopped by alarm() if it does).
weft_c_test(c_fork weft_c_fork SOURCE test_fork.c SANITIZED)

# weft_set_threads: 1 = no thread besides the caller's, n = n workers, the same bits for all.
weft_c_test(c_threads weft_c_threads SOURCE test_threads.c)
if(WEFT_TEST_SANITIZERS)
  # The suppressions weft installs for ThreadSanitizer users must silence every report that
  # comes from the uninstrumented library.
  weft_c_program(weft_c_threads_tsan SOURCES test_threads.c LIBS Weft::weft_static FLAGS -fsanitize=thread)
  add_test(NAME c_threads_tsan COMMAND weft_c_threads_tsan)
  set_tests_properties(c_threads_tsan PROPERTIES
    ENVIRONMENT "TSAN_OPTIONS=halt_on_error=1:exitcode=66:suppressions=${CMAKE_CURRENT_SOURCE_DIR}/tsan.supp")
endif()

if(WEFT_BUILD_EXAMPLES)
  # A small saddle written as OBJ, flattened by the example; the output must hold v, vt, f a/a.
  set(_obj "${CMAKE_CURRENT_BINARY_DIR}/saddle.obj")
  set(_text "# z = x y / 4 on a 9 x 9 grid\n")
  foreach(j RANGE 0 8)
    foreach(i RANGE 0 8)
      math(EXPR x "${i} - 4")
      math(EXPR y "${j} - 4")
      math(EXPR z "(${i} - 4) * (${j} - 4)")
      string(APPEND _text "v ${x} ${y} ${z}e-1\n")
    endforeach()
  endforeach()
  foreach(j RANGE 0 7)
    foreach(i RANGE 0 7)
      math(EXPR a "${j} * 9 + ${i} + 1")
      math(EXPR b "${a} + 1")
      math(EXPR c "${a} + 9")
      math(EXPR d "${c} + 1")
      string(APPEND _text "f ${a} ${b} ${d}\nf ${a} ${d} ${c}\n")
    endforeach()
  endforeach()
  file(WRITE "${_obj}" "${_text}")
  add_test(NAME example_flatten
           COMMAND "${CMAKE_COMMAND}" -DEXE=$<TARGET_FILE:flatten> -DIN=${_obj}
                   -DOUT=${CMAKE_CURRENT_BINARY_DIR}/saddle_uv.obj -P "${CMAKE_CURRENT_SOURCE_DIR}/run_example.cmake")
endif()

# A program linked straight against the cargo build (-L target/release -lweft) starts.
add_test(NAME cargo_build_link
         COMMAND sh "${CMAKE_CURRENT_SOURCE_DIR}/cargo_link_test.sh" "${WEFT_CARGO_TARGET_DIR}/release"
                 "${WEFT_ROOT}/include" "${CMAKE_CURRENT_SOURCE_DIR}/consumer/consumer.c" "${CMAKE_C_COMPILER}"
                 "${CMAKE_CURRENT_BINARY_DIR}/cargo-link-test")

# Install into a scratch prefix and build + run a consumer with CMake and with pkg-config.
add_test(NAME install_consumer
         COMMAND sh "${CMAKE_CURRENT_SOURCE_DIR}/install_test.sh" "${CMAKE_BINARY_DIR}"
                 "${CMAKE_CURRENT_BINARY_DIR}/install-test" "${CMAKE_CURRENT_SOURCE_DIR}/consumer"
                 "${CMAKE_C_COMPILER}" "${CMAKE_COMMAND}")
