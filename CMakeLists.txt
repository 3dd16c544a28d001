cmake_minimum_required(VERSION 3.22)
project(slosh VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(SLOSH_SANITIZE "Build with AddressSanitizer and UBSan" OFF)
option(SLOSH_NATIVE "Tune for this machine's CPU (-march=native)" OFF)

# Every dependency comes from a Debian package; nothing is fetched at build time.
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(yaml-cpp REQUIRED)
find_package(fmt REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(NLopt REQUIRED)

add_compile_options(-Wall -Wextra -Wpedantic)
if(SLOSH_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
if(SLOSH_NATIVE)
  add_compile_options(-march=native)
endif()

add_subdirectory(sph)
add_subdirectory(geometry)
add_subdirectory(optimize)
add_subdirectory(studies)
add_subdirectory(app)

include(CTest)
if(BUILD_TESTING)
  add_subdirectory(tests)
endif()
