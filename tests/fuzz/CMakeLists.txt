# libFuzzer targets, one per reader (RECTATLAS_BUILD_FUZZ=ON, clang only). The top-level CMake
# compiles everything with -fsanitize=fuzzer-no-link; here the fuzzer's main is linked in.
# Run them with scripts/fuzz.sh.
foreach(format obj ply off stl)
  add_executable(fuzz_${format} fuzz_${format}.cpp)
  target_link_libraries(fuzz_${format} PRIVATE rectatlas rectatlas_build_flags)
  target_link_options(fuzz_${format} PRIVATE -fsanitize=fuzzer)
endforeach()
