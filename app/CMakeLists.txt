file(GLOB APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(slosh ${APP_SOURCES})
target_link_libraries(slosh PRIVATE slosh_optimize slosh_studies slosh_geometry slosh_sph CLI11::CLI11 fmt::fmt nlohmann_json::nlohmann_json)
target_compile_definitions(slosh PRIVATE SLOSH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
