# libFuzzer harnesses for every reader of outside files (scripts/fuzz.sh builds and runs them; the
# libraries are compiled with -fsanitize=fuzzer-no-link,address,undefined by MIEN_FUZZ).
foreach(name pts list imglab manifest scheme model fap_table image train_part boxes)
  add_executable(fuzz_${name} fuzz_${name}.cpp)
  target_link_libraries(fuzz_${name} PRIVATE mien::fap)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
endforeach()
