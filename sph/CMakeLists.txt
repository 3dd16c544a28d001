file(GLOB SPH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(slosh_sph ${SPH_SOURCES})
target_include_directories(slosh_sph PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(slosh_sph PUBLIC OpenMP::OpenMP_CXX PRIVATE fmt::fmt)
