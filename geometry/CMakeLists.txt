file(GLOB GEOMETRY_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(slosh_geometry ${GEOMETRY_SOURCES})
target_include_directories(slosh_geometry PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(slosh_geometry PUBLIC slosh_sph yaml-cpp PRIVATE fmt::fmt)
