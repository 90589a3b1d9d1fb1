find_package(GTest REQUIRED)
include(GoogleTest)

# One test executable per room: tests/<room>/*_test.cpp.
set(EARS_TEST_DATA_DIR ${PROJECT_SOURCE_DIR})
get_filename_component(EARS_SHARED_DIR ${PROJECT_SOURCE_DIR}/../shared ABSOLUTE)

foreach(room core scene media rrs render)
  file(GLOB _sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${room}/*.cpp)
  if(NOT _sources)
    continue()
  endif()
  set(_exe test_${room})
  add_executable(${_exe} ${_sources} ${CMAKE_CURRENT_SOURCE_DIR}/support/test_main.cpp)
  target_include_directories(${_exe} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_options(${_exe} PRIVATE ${EARS_WARNINGS})
  target_compile_definitions(${_exe} PRIVATE
      EARS_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
      EARS_SHARED_DIR="${EARS_SHARED_DIR}"
      EARS_BINARY="${PROJECT_BINARY_DIR}/ears")
  # Each room's tests link only that room's library (and what it depends on), so a room
  # can be built and tested while others are in progress.
  if(room STREQUAL "render")
    target_link_libraries(${_exe} PRIVATE ears_render GTest::gtest)
    add_dependencies(${_exe} ears)
  else()
    target_link_libraries(${_exe} PRIVATE ears_${room} GTest::gtest)
  endif()
  gtest_discover_tests(${_exe} DISCOVERY_MODE PRE_TEST
                       WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}
                       PROPERTIES LABELS ${room} TIMEOUT 600)
endforeach()

if(EARS_BUILD_BENCH)
  add_subdirectory(bench)
endif()
