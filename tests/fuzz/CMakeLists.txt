# libFuzzer targets for the readers of untrusted text: task files (YAML, INI) and CSV (compare).
# Added by the top-level CMakeLists only with SCARASIM_FUZZ=ON and clang; run them with scripts/fuzz.sh.
foreach(target fuzz_yaml_task fuzz_ini_task fuzz_csv)
  add_executable(${target} ${target}.cpp)
  target_link_libraries(${target} PRIVATE scarasim::scarasim)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
endforeach()
add_custom_target(fuzz_targets DEPENDS fuzz_yaml_task fuzz_ini_task fuzz_csv)
