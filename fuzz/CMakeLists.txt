# Fuzzing of the model-file loaders (see docs/file-formats.md, "Fuzzing the model loaders").
#
# liex-fuzz-replay links the libFuzzer entry point (load_model_fuzz.cpp) with a driver that feeds it a
# generated corpus and systematic mutations; it builds with any compiler and runs in the test suite
# (under ASan + UBSan when LIEX_SANITIZE=ON).
add_executable(liex-fuzz-replay replay_main.cpp load_model_fuzz.cpp)
target_link_libraries(liex-fuzz-replay PRIVATE liex::liex liex_dev_flags)
add_test(NAME fuzz.load_model_replay COMMAND liex-fuzz-replay)
set_tests_properties(fuzz.load_model_replay PROPERTIES PASS_REGULAR_EXPRESSION "fuzz replay: [0-9]+ inputs .*, [1-9][0-9]* decoded and exercised, no crash")

# The real libFuzzer binary, with a compiler that supports -fsanitize=fuzzer (clang++).
option(LIEX_BUILD_FUZZERS "Build the libFuzzer targets (needs a compiler with -fsanitize=fuzzer, e.g. clang++)" OFF)
if(LIEX_BUILD_FUZZERS)
  include(CheckCXXSourceCompiles)
  set(CMAKE_REQUIRED_FLAGS "-fsanitize=fuzzer")
  check_cxx_source_compiles([=[
    #include <cstddef>
    #include <cstdint>
    extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t*, std::size_t) { return 0; }
  ]=] LIEX_HAVE_LIBFUZZER)
  unset(CMAKE_REQUIRED_FLAGS)
  if(LIEX_HAVE_LIBFUZZER)
    add_executable(liex-fuzz-load-model load_model_fuzz.cpp)
    target_link_libraries(liex-fuzz-load-model PRIVATE liex::liex)
    target_compile_options(liex-fuzz-load-model PRIVATE -g -O1 -fno-omit-frame-pointer
      -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined)
    target_link_options(liex-fuzz-load-model PRIVATE -fsanitize=fuzzer,address,undefined)
  else()
    message(WARNING "LIEX_BUILD_FUZZERS=ON but ${CMAKE_CXX_COMPILER} does not support -fsanitize=fuzzer "
                    "(configure with CXX=clang++); liex-fuzz-load-model is not built")
  endif()
endif()
