file(GLOB SPH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(slosh_sph ${SPH_SOURCES})
target_include_directories(slosh_sph PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(slosh_sph PUBLIC OpenMP::OpenMP_CXX PRIVATE fmt::fmt)
if(SLOSH_TSAN)
  # The pair sweep's target_clones are resolved by an ifunc resolver that the
  # dynamic loader runs before ThreadSanitizer's runtime is up: instrumented,
  # it crashes every program at start. The default clone gives the same bits.
  set_source_files_properties(src/fluid_forces.cpp PROPERTIES COMPILE_DEFINITIONS SLOSH_NO_CLONES)
endif()
