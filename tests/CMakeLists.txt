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

# The cross-check against Blender Cycles (tests/cycles, issue 14). The tests of its own
# Python code run with any Python 3; the quick twin renders run when Blender is installed
# (scripts/install-deps.sh --with-blender) and report "skipped" otherwise.
find_program(EARS_PYTHON3 python3)
if(EARS_PYTHON3)
  foreach(module block_compare twin_scene)
    add_test(NAME cycles.${module}
             COMMAND ${EARS_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/cycles/test_${module}.py)
    set_tests_properties(cycles.${module} PROPERTIES LABELS cycles TIMEOUT 120)
  endforeach()
endif()
# The benchmark suite machinery end to end on the smoke suite (tests/bench/suite.py).
if(EARS_PYTHON3)
  add_test(NAME bench.smoke_suite
           COMMAND ${EARS_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/bench/test_suite.py)
  set_tests_properties(bench.smoke_suite PROPERTIES LABELS bench TIMEOUT 600
                       ENVIRONMENT EARS_BINARY=${PROJECT_BINARY_DIR}/ears)
  # The arithmetic of tests/bench/headroom_table.py.
  add_test(NAME bench.headroom_table
           COMMAND ${EARS_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/bench/test_headroom_table.py)
  set_tests_properties(bench.headroom_table PROPERTIES LABELS bench TIMEOUT 60)
  # The report in headless Chromium; skipped (exit 77) when Chromium is not installed
  # (scripts/install-deps.sh --with-chromium).
  add_test(NAME bench.report_in_browser
           COMMAND ${EARS_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/bench/test_report_browser.py)
  set_tests_properties(bench.report_in_browser PROPERTIES LABELS bench TIMEOUT 600
                       SKIP_RETURN_CODE 77 ENVIRONMENT EARS_BINARY=${PROJECT_BINARY_DIR}/ears)
endif()
add_test(NAME cycles.quick_twin_renders
         COMMAND ${PROJECT_SOURCE_DIR}/scripts/cycles-check.sh --quick
                 --out ${CMAKE_CURRENT_BINARY_DIR}/cycles-check)
set_tests_properties(cycles.quick_twin_renders PROPERTIES
                     SKIP_RETURN_CODE 77 LABELS cycles TIMEOUT 900
                     ENVIRONMENT EARS_BINARY=${PROJECT_BINARY_DIR}/ears)

# `cmake --install` into a temporary prefix gives a renderer that renders an installed
# scene (issue 12, build hygiene).
add_test(NAME install.usable
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/install_test.sh ${PROJECT_BINARY_DIR})
set_tests_properties(install.usable PROPERTIES LABELS install TIMEOUT 300)

# Renders on two MPI ranks (-DEARS_MPI=ON): the GoogleTest executable under mpirun, and the
# command line end to end (tests/mpi/mpi_cli_test.sh). Loopback only; root needs Open MPI's
# consent variables.
if(EARS_MPI)
  set(_mpi_env OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
               OMPI_MCA_rmaps_base_oversubscribe=1)
  add_executable(test_mpi ${CMAKE_CURRENT_SOURCE_DIR}/mpi/mpi_render_test.cpp)
  target_include_directories(test_mpi PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_options(test_mpi PRIVATE ${EARS_WARNINGS})
  target_compile_definitions(test_mpi PRIVATE EARS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_link_libraries(test_mpi PRIVATE ears_render ears_mpi GTest::gtest)
  add_test(NAME mpi.two_ranks
           COMMAND ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} 2 --oversubscribe
                   $<TARGET_FILE:test_mpi>)
  add_test(NAME mpi.command_line
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/mpi/mpi_cli_test.sh ${PROJECT_BINARY_DIR}/ears
                   ${MPIEXEC_EXECUTABLE})
  set_tests_properties(mpi.two_ranks mpi.command_line PROPERTIES
                       LABELS mpi TIMEOUT 600 RUN_SERIAL TRUE ENVIRONMENT "${_mpi_env}")
endif()

if(EARS_BUILD_BENCH)
  add_subdirectory(bench)
endif()

# Fuzz targets: libFuzzer binaries with -DEARS_FUZZ=ON, corpus replays in ctest otherwise.
add_subdirectory(fuzz)
