file(GLOB_RECURSE STUDIES_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(slosh_studies ${STUDIES_SOURCES})
target_include_directories(slosh_studies PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(slosh_studies PUBLIC slosh_geometry slosh_sph nlohmann_json::nlohmann_json PRIVATE fmt::fmt)
