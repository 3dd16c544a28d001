cmake_minimum_required(VERSION 3.22)
project(slosh VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(SLOSH_SANITIZE "Build with AddressSanitizer and UBSan" OFF)
option(SLOSH_NATIVE "Tune for this machine's CPU (-march=native)" OFF)
option(SLOSH_FUZZ "Build the libFuzzer targets (clang; ASan and UBSan on everything)" OFF)
option(SLOSH_TSAN "Build with ThreadSanitizer (the MPI pump's threads, scripts/tsan.sh)" OFF)

# Every dependency comes from a Debian package; nothing is fetched at build time.
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(yaml-cpp REQUIRED)
find_package(fmt REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(NLopt REQUIRED)
# Boost.Math (header-only, Debian's libboost-math-dev): distributions and quantiles.
find_package(Boost 1.74 REQUIRED)
# Studies fanned out over MPI ranks (docs/cluster.md): AUTO uses MPI when it
# is there, ON requires it, OFF builds the single-machine program.
set(SLOSH_MPI AUTO CACHE STRING "Build with MPI: AUTO, ON or OFF")
set_property(CACHE SLOSH_MPI PROPERTY STRINGS AUTO ON OFF)
if(SLOSH_MPI STREQUAL "ON")
  find_package(MPI REQUIRED COMPONENTS CXX)
elseif(SLOSH_MPI STREQUAL "AUTO")
  find_package(MPI COMPONENTS CXX)
elseif(NOT SLOSH_MPI STREQUAL "OFF")
  message(FATAL_ERROR "SLOSH_MPI = ${SLOSH_MPI}: use AUTO, ON or OFF")
endif()
if(MPI_CXX_FOUND AND NOT SLOSH_MPI STREQUAL "OFF")
  set(SLOSH_WITH_MPI ON)
  message(STATUS "slosh: MPI ${MPI_CXX_VERSION} (studies over ranks, docs/cluster.md)")
else()
  set(SLOSH_WITH_MPI OFF)
  message(STATUS "slosh: without MPI (SLOSH_MPI=${SLOSH_MPI})")
endif()

add_compile_options(-Wall -Wextra -Wpedantic)
# No fused multiply-add contraction (GCC contracts by default in C++ wherever
# the target has FMA: the AVX-512 gather, a SLOSH_NATIVE build): a*b+c fused
# rounds once instead of twice, so results would depend on the CPU and the
# build. With this, the AVX-512, AVX2 and default paths of the portable build
# give the same bits (a SLOSH_NATIVE build still does not: docs/performance.md).
add_compile_options(-ffp-contract=off)
if(SLOSH_SANITIZE)
  # Undefined behaviour stops the program (a test fails) instead of a line in its output.
  # Not vptr (the dynamic type of polymorphic objects): a third of the test
  # files' compile time under the sanitizers, for a check this code (one
  # small class hierarchy, sph::Motion) gains little from.
  add_compile_options(-fsanitize=address,undefined -fno-sanitize=vptr -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
if(SLOSH_TSAN)
  # The threads a study starts (cluster::farm's pump, its local slot and the
  # client threads of concurrently(), the parallel cases) checked for races.
  # OpenMP's own threads are not: libgomp is not built with TSan and its
  # barriers would read as races, so scripts/tsan.sh runs one OpenMP thread.
  if(SLOSH_SANITIZE)
    message(FATAL_ERROR "SLOSH_TSAN and SLOSH_SANITIZE: ThreadSanitizer cannot be combined with AddressSanitizer")
  endif()
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
  add_link_options(-fsanitize=thread)
endif()
if(SLOSH_FUZZ)
  include(CheckCXXSourceCompiles)
  set(CMAKE_REQUIRED_FLAGS "-fsanitize=fuzzer")
  check_cxx_source_compiles("extern \"C\" int LLVMFuzzerTestOneInput(const unsigned char*, unsigned long) { return 0; }"
                            SLOSH_HAS_LIBFUZZER)
  unset(CMAKE_REQUIRED_FLAGS)
  if(NOT SLOSH_HAS_LIBFUZZER)
    message(FATAL_ERROR "SLOSH_FUZZ: ${CMAKE_CXX_COMPILER} cannot build libFuzzer targets (use clang++ with Debian's libclang-rt-14-dev)")
  endif()
  # -Wno-pass-failed: clang cannot vectorise the pair sweep's omp simd loop under the sanitizers, and says so.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer
                      -Wno-pass-failed)
  add_link_options(-fsanitize=address,undefined)
endif()
if(SLOSH_NATIVE)
  add_compile_options(-march=native)
endif()

add_subdirectory(sph)
add_subdirectory(geometry)
add_subdirectory(optimize)
add_subdirectory(studies)
if(SLOSH_FUZZ)
  add_subdirectory(tests/fuzz)
else()
  add_subdirectory(app)
endif()

include(CTest)
if(BUILD_TESTING AND NOT SLOSH_FUZZ)
  add_subdirectory(tests)
endif()
