# Fuzz targets for every reader of untrusted input (issue 12). One source per target,
# <name>_fuzz.cpp, defining LLVMFuzzerTestOneInput.
#  * -DEARS_FUZZ=ON (clang only; scripts/fuzz.sh): each is a libFuzzer binary, with the
#    whole build instrumented for coverage and AddressSanitizer + UBSan.
#  * otherwise: each is linked with replay_main.cpp, and ctest replays the checked-in seed
#    corpus (corpus/<name>/) and every past crash input (crashes/<name>/) through it.
set(_fuzz_targets xml_loader obj_reader ply_reader serialized_reader vol_reader vdb_reader
    image_reader)
if(NOT EARS_FUZZ)
  add_library(fuzz_replay OBJECT replay_main.cpp)
  target_compile_options(fuzz_replay PRIVATE ${EARS_WARNINGS})
endif()
foreach(target ${_fuzz_targets})
  set(_exe fuzz_${target})
  if(EARS_FUZZ)
    add_executable(${_exe} ${target}_fuzz.cpp)
    target_link_options(${_exe} PRIVATE -fsanitize=fuzzer)
  else()
    add_executable(${_exe} ${target}_fuzz.cpp $<TARGET_OBJECTS:fuzz_replay>)
    set(_inputs)
    foreach(folder corpus crashes)
      if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/${target})
        list(APPEND _inputs ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/${target})
      endif()
    endforeach()
    if(_inputs)
      add_test(NAME fuzz.${target}_replay COMMAND ${_exe} ${_inputs})
      set_tests_properties(fuzz.${target}_replay PROPERTIES LABELS fuzz TIMEOUT 300)
    endif()
  endif()
  target_include_directories(${_exe} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_options(${_exe} PRIVATE ${EARS_WARNINGS})
  target_link_libraries(${_exe} PRIVATE ears_scene)
endforeach()
