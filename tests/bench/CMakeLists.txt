# Benchmarks are built, never run by ctest: speed is measured by hand and recorded in
# docs/performance.md (see the README of this folder).
file(GLOB _bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
foreach(src ${_bench_sources})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_compile_options(${name} PRIVATE ${EARS_WARNINGS})
  target_link_libraries(${name} PRIVATE ears_render CLI11::CLI11 nlohmann_json::nlohmann_json)
endforeach()
get_filename_component(_shared ${PROJECT_SOURCE_DIR}/../shared ABSOLUTE)
foreach(src ${_bench_sources})
  get_filename_component(name ${src} NAME_WE)
  target_compile_definitions(${name} PRIVATE EARS_BENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                             EARS_BENCH_SHARED_DIR="${_shared}")
endforeach()
