# Fuzz targets (libFuzzer), one per reader of outside data (docs/fuzzing.md).
# Built by the `fuzz` preset (clang, ASan + UBSan); run by scripts/fuzz.sh.
set(SLOSH_FUZZ_TARGETS scene study optimization motion_table reference journal snapshot)
add_custom_target(fuzz_all)
foreach(t IN LISTS SLOSH_FUZZ_TARGETS)
  add_executable(fuzz_${t} fuzz_${t}.cpp)
  target_link_libraries(fuzz_${t} PRIVATE slosh_optimize slosh_studies slosh_geometry slosh_sph yaml-cpp fmt::fmt)
  target_link_options(fuzz_${t} PRIVATE -fsanitize=fuzzer)
  target_compile_definitions(fuzz_${t} PRIVATE SLOSH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(fuzz_all fuzz_${t})
endforeach()
