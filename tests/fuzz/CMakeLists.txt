# libFuzzer targets (RECTATLAS_BUILD_FUZZ=ON, clang only): one per reader, one for the format
# sniffer and one for the whole io::read_mesh. The top-level CMake compiles everything with
# -fsanitize=fuzzer-no-link; here the fuzzer's main is linked in. Run them with scripts/fuzz.sh
# (seed corpora in corpus/, keyword dictionaries in dict/).
foreach(target obj ply off stl sniff read_mesh)
  add_executable(fuzz_${target} fuzz_${target}.cpp)
  target_link_libraries(fuzz_${target} PRIVATE rectatlas rectatlas_build_flags)
  target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
endforeach()
