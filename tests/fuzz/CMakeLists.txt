# libFuzzer targets (HYSIM_FUZZ=ON, clang: `cmake --preset fuzz`), run briefly by .ci/fuzz on seed
# corpora from the case library, a generated recording and tests/fuzz/corpus/.
# The code under test gets libFuzzer's coverage instrumentation and ASan/UBSan checks.
foreach(module base pathology haptics scenarios)
  target_compile_options(hysim_${module} PRIVATE -fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer)
endforeach()

# target -> the module it reads through
set(fuzz_targets case=scenarios recording=scenarios replay=scenarios mesh=pathology script=haptics)
foreach(entry IN LISTS fuzz_targets)
  string(REPLACE "=" ";" pair "${entry}")
  list(GET pair 0 target)
  list(GET pair 1 module)
  add_executable(${target}_fuzz ${target}_fuzz.cpp)
  target_link_libraries(${target}_fuzz PRIVATE hysim::${module})
  hysim_target_options(${target}_fuzz)
  target_compile_options(${target}_fuzz PRIVATE -fsanitize=fuzzer,address,undefined -fno-omit-frame-pointer)
  target_link_options(${target}_fuzz PRIVATE -fsanitize=fuzzer,address,undefined)
endforeach()

# A recording to seed the recording fuzzers' corpus with (writes its path argument).
add_executable(make_seed_recording make_seed_recording.cpp)
target_link_libraries(make_seed_recording PRIVATE hysim::scenarios)
hysim_target_options(make_seed_recording)
target_link_options(make_seed_recording PRIVATE -fsanitize=address,undefined)
