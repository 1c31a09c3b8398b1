# examples/c, built by cmake/CMakeLists.txt.
foreach(example flatten bench_overhead)
  add_executable(${example} ${example}.c)
  target_link_libraries(${example} PRIVATE Weft::weft_static)
  set_target_properties(${example} PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
  target_compile_definitions(${example} PRIVATE _POSIX_C_SOURCE=200809L)
  target_compile_options(${example} PRIVATE -Wall -Wextra -Werror -pedantic)
endforeach()
target_link_libraries(bench_overhead PRIVATE m)
if(MINGW)
  # clock_gettime comes from winpthreads there.
  target_link_libraries(bench_overhead PRIVATE pthread)
endif()
