file(GLOB_RECURSE STUDIES_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(slosh_studies ${STUDIES_SOURCES})
target_include_directories(slosh_studies PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(slosh_studies PUBLIC slosh_geometry slosh_sph nlohmann_json::nlohmann_json PRIVATE fmt::fmt Eigen3::Eigen NLopt::nlopt Boost::headers)
if(SLOSH_WITH_MPI)
  # Only cluster.cpp speaks MPI; the interface (studies/cluster.hpp) does not.
  target_link_libraries(slosh_studies PRIVATE MPI::MPI_CXX)
  set_source_files_properties(src/driver/cluster.cpp PROPERTIES COMPILE_DEFINITIONS SLOSH_HAVE_MPI=1)
endif()

# The source revision, rewritten by every build (only when it changed).
set(SLOSH_BUILD_INFO ${CMAKE_CURRENT_BINARY_DIR}/build_info.cpp)
add_custom_target(slosh_build_info
  COMMAND ${CMAKE_COMMAND} -DSRC=${PROJECT_SOURCE_DIR} -DOUT=${SLOSH_BUILD_INFO} -P ${PROJECT_SOURCE_DIR}/cmake/build_info.cmake
  BYPRODUCTS ${SLOSH_BUILD_INFO}
  COMMENT "source revision")
target_sources(slosh_studies PRIVATE ${SLOSH_BUILD_INFO})
add_dependencies(slosh_studies slosh_build_info)
