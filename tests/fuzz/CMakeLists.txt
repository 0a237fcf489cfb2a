# libFuzzer targets (HYSIM_FUZZ=ON, clang: `cmake --preset fuzz`), run briefly by .ci/fuzz on a
# seed corpus from the case library and a generated recording.
# The code under test gets libFuzzer's coverage instrumentation and ASan/UBSan checks.
target_compile_options(hysim_scenarios PRIVATE -fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer)

foreach(target case recording)
  add_executable(${target}_fuzz ${target}_fuzz.cpp)
  target_link_libraries(${target}_fuzz PRIVATE hysim::scenarios)
  hysim_target_options(${target}_fuzz)
  target_compile_options(${target}_fuzz PRIVATE -fsanitize=fuzzer,address,undefined -fno-omit-frame-pointer)
  target_link_options(${target}_fuzz PRIVATE -fsanitize=fuzzer,address,undefined)
endforeach()

# A recording to seed the recording fuzzer's corpus with (writes its path argument).
add_executable(make_seed_recording make_seed_recording.cpp)
target_link_libraries(make_seed_recording PRIVATE hysim::scenarios)
hysim_target_options(make_seed_recording)
target_link_options(make_seed_recording PRIVATE -fsanitize=address,undefined)
