# libFuzzer targets for the readers of user files: glTF models, scene files and grammars (.lsys).
# Built only with clang (preset fuzz, which instruments every library with -fsanitize=fuzzer-no-link
# plus ASan and UBSan); tools/fuzz builds and runs them briefly.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "FROND_FUZZ needs clang (cmake --preset fuzz); the compiler is ${CMAKE_CXX_COMPILER_ID}")
endif()
foreach(target fuzz_model fuzz_scene fuzz_lsys)
  add_executable(${target} ${target}.cpp)
  target_link_libraries(${target} PRIVATE frond_scene frond_model frond_lsys frond_warnings)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
endforeach()
