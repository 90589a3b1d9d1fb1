cmake_minimum_required(VERSION 3.25)
project(ears_renderer LANGUAGES CXX)

# Release by default: this is a renderer, a Debug build is 10x slower.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(EARS_BUILD_TESTS "Build the GoogleTest suite" ON)
option(EARS_BUILD_BENCH "Build the benchmarks in tests/bench" ON)
# CI builds with warnings as errors (.ci/run); a user's newer compiler should not fail.
option(EARS_WERROR "Treat compiler warnings as errors" OFF)
# One image rendered by several processes (`mpirun -np N ears ...`, docs/mpi.md): Open MPI
# from Debian (libopenmpi-dev), found with CMake's FindMPI. Off by default: a build
# without it renders on one machine and needs no MPI.
option(EARS_MPI "Build the MPI renderer (mpirun -np N build/ears ...)" OFF)
# Sanitizers for the whole build, e.g. -DEARS_SANITIZE=address,undefined or thread
# (scripts/sanitize.sh builds into build-<name> and runs the tests under them).
set(EARS_SANITIZE "" CACHE STRING "Comma-separated -fsanitize= list (empty: none)")
# libFuzzer builds (tests/fuzz, scripts/fuzz.sh): clang, every library instrumented for
# coverage, AddressSanitizer and UBSan.
option(EARS_FUZZ "Build the fuzz targets in tests/fuzz as libFuzzer binaries (clang)" OFF)
if(EARS_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "EARS_FUZZ needs clang (e.g. CXX=clang++ cmake -DEARS_FUZZ=ON ...)")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()
if(EARS_SANITIZE)
  add_compile_options(-fsanitize=${EARS_SANITIZE} -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=${EARS_SANITIZE})
endif()
# UBSan stays off inside OpenVDB's own reader templates, which media/vdb_grid.cpp
# instantiates (tests/fuzz/openvdb-ignorelist.txt says why): clang takes the ignorelist;
# GCC has none, so there the one check those templates fail on a corrupt file (a byte read
# into a bool) is off for that file alone.
if(EARS_FUZZ OR EARS_SANITIZE MATCHES "undefined")
  if(CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    set_source_files_properties(
      media/vdb_grid.cpp PROPERTIES COMPILE_OPTIONS
      "-fsanitize-ignorelist=${CMAKE_CURRENT_SOURCE_DIR}/tests/fuzz/openvdb-ignorelist.txt")
  else()
    set_source_files_properties(media/vdb_grid.cpp PROPERTIES COMPILE_OPTIONS -fno-sanitize=bool)
  endif()
endif()

# --- dependencies (Debian 12 packages; see scripts/install-deps.sh) ---------------------
find_package(embree 3 REQUIRED)
find_package(TBB REQUIRED)
find_package(OpenEXR REQUIRED)
find_package(pugixml REQUIRED)
find_package(tinyobjloader REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(ZLIB REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(STB REQUIRED IMPORTED_TARGET stb)
# OpenVDB ships only a find-module (FindOpenVDB.cmake) in its own cmake folder under the
# library directory; search the usual prefixes (or -DOpenVDB_MODULE_DIR=...) for it.
find_path(OpenVDB_MODULE_DIR FindOpenVDB.cmake
          PATH_SUFFIXES lib/${CMAKE_LIBRARY_ARCHITECTURE}/cmake/OpenVDB lib/cmake/OpenVDB
                        lib64/cmake/OpenVDB
          DOC "Folder holding OpenVDB's FindOpenVDB.cmake")
if(NOT OpenVDB_MODULE_DIR)
  message(FATAL_ERROR "FindOpenVDB.cmake not found: install libopenvdb-dev "
                      "(scripts/install-deps.sh) or pass -DOpenVDB_MODULE_DIR=<folder>")
endif()
list(APPEND CMAKE_MODULE_PATH ${OpenVDB_MODULE_DIR})
find_package(OpenVDB REQUIRED)

# GCC's -Wconversion (implicit conversions that may change a value, without the sign
# conversions of -Wsign-conversion) is clean; clang's -Wconversion also includes
# -Wsign-conversion, which the code does not follow (size_t/int indices), so clang builds
# (fuzzing) leave it out.
set(EARS_WARNINGS -Wall -Wextra -Wshadow)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  list(APPEND EARS_WARNINGS -Wconversion)
endif()
if(EARS_WERROR)
  list(APPEND EARS_WARNINGS -Werror)
endif()

# Every room is a static library; sources are picked up by folder so that adding a file
# needs no edit here.
function(ears_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_library(${name} STATIC ${ARG_SOURCES})
  target_include_directories(${name} PUBLIC ${PROJECT_SOURCE_DIR}/src ${PROJECT_SOURCE_DIR})
  target_compile_options(${name} PRIVATE ${EARS_WARNINGS})
  target_link_libraries(${name} PUBLIC ${ARG_DEPS})
endfunction()

file(GLOB EARS_CORE_SOURCES CONFIGURE_DEPENDS src/core/*.cpp)
ears_library(ears_core SOURCES ${EARS_CORE_SOURCES}
             DEPS OpenEXR::OpenEXR PkgConfig::STB TBB::tbb)

# media/: algorithms only (media, phase functions, grids, tracking); it depends on
# src/core and nothing above. Building media from scene files is src/scene's
# (scene/media_factory.cpp, beside the other factories).
file(GLOB_RECURSE EARS_MEDIA_SOURCES CONFIGURE_DEPENDS media/*.cpp)
ears_library(ears_media SOURCES ${EARS_MEDIA_SOURCES} DEPS ears_core OpenVDB::openvdb)

file(GLOB_RECURSE EARS_SCENE_SOURCES CONFIGURE_DEPENDS src/scene/*.cpp)
ears_library(ears_scene SOURCES ${EARS_SCENE_SOURCES}
             DEPS ears_core ears_media embree pugixml::pugixml tinyobjloader::tinyobjloader ZLIB::ZLIB)

file(GLOB_RECURSE EARS_RRS_SOURCES CONFIGURE_DEPENDS rrs/*.cpp)
ears_library(ears_rrs SOURCES ${EARS_RRS_SOURCES} DEPS ears_core TBB::tbb)

file(GLOB_RECURSE EARS_RENDER_SOURCES CONFIGURE_DEPENDS src/render/*.cpp)
ears_library(ears_render SOURCES ${EARS_RENDER_SOURCES}
             DEPS ears_scene ears_media ears_rrs TBB::tbb nlohmann_json::nlohmann_json)

file(GLOB EARS_APP_SOURCES CONFIGURE_DEPENDS src/app/*.cpp)
add_executable(ears ${EARS_APP_SOURCES})
target_compile_options(ears PRIVATE ${EARS_WARNINGS})
target_link_libraries(ears PRIVATE ears_render CLI11::CLI11 nlohmann_json::nlohmann_json)

# src/mpi/: MPI_COMM_WORLD as the renderer's ProcessGroup (src/core/process_group.h).
if(EARS_MPI)
  find_package(MPI REQUIRED COMPONENTS CXX)
  file(GLOB EARS_MPI_SOURCES CONFIGURE_DEPENDS src/mpi/*.cpp)
  ears_library(ears_mpi SOURCES ${EARS_MPI_SOURCES} DEPS ears_core MPI::MPI_CXX)
  target_compile_definitions(ears PRIVATE EARS_MPI)
  target_link_libraries(ears PRIVATE ears_mpi)
endif()

# `cmake --install build [--prefix DIR]`: the renderer (its libraries are static), the
# project's scenes (without generated grids) and the documentation.
include(GNUInstallDirs)
install(TARGETS ears RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY scenes/ DESTINATION ${CMAKE_INSTALL_DATADIR}/ears/scenes
        PATTERN "*.vdb" EXCLUDE)
install(FILES README.md DESTINATION ${CMAKE_INSTALL_DOCDIR})
install(DIRECTORY docs/ DESTINATION ${CMAKE_INSTALL_DOCDIR})

if(EARS_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
