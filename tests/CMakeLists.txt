find_package(Catch2 2 REQUIRED)
include(Catch)
file(GLOB TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
add_executable(slosh_tests main.cpp print_check.cpp ${TEST_SOURCES})
target_link_libraries(slosh_tests PRIVATE slosh_studies slosh_geometry slosh_sph Catch2::Catch2 fmt::fmt yaml-cpp nlohmann_json::nlohmann_json)
if(TARGET slosh_optimize)
  target_link_libraries(slosh_tests PRIVATE slosh_optimize)
endif()
target_compile_definitions(slosh_tests PRIVATE SLOSH_SOURCE_DIR="${PROJECT_SOURCE_DIR}" SLOSH_BINARY="$<TARGET_FILE:slosh>")
add_dependencies(slosh_tests slosh)
# Two labels by purpose: `ctest -L fast` (everything but the physics runs
# tagged [slow]: under a minute) and `ctest -L slow`; plain ctest runs both.
# OMP_WAIT_POLICY is left at its default: passive waits made the hydrostatic
# test 7.8 s instead of 5.4 s on the idle 2-core machine (ctest runs one test
# at a time, so spinning threads compete with nothing).
catch_discover_tests(slosh_tests TEST_SPEC "~[slow]" PROPERTIES LABELS fast)
catch_discover_tests(slosh_tests TEST_SPEC "[slow]" PROPERTIES LABELS slow)
# The full disk of the fault tests (test_faults.cpp): a library LD_PRELOADed
# into slosh that fails writes with ENOSPC past a byte budget.
add_library(slosh_full_disk MODULE faults/full_disk.cpp)
target_link_libraries(slosh_full_disk PRIVATE ${CMAKE_DL_LIBS})
target_compile_definitions(slosh_tests PRIVATE SLOSH_FAULT_PRELOAD="$<TARGET_FILE:slosh_full_disk>")
add_dependencies(slosh_tests slosh_full_disk)
