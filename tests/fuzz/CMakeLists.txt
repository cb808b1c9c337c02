# libFuzzer targets of the hardware bridge's parsers, built with clang (Debian's clang ships
# libFuzzer) whatever compiler builds the rest: the parsers are plain C++17 with no dependency.
# `fuzz_short` (a CTest test) runs each for a few seconds from the seed corpus; a longer run by
# hand: docs/HARDWARE.md.
find_program(DEVRE_CLANGXX NAMES clang++ clang++-14)
if(NOT DEVRE_CLANGXX)
  message(STATUS "clang++ not found: the fuzz targets are not built")
  return()
endif()
set(fuzz_flags -std=c++17 -g -O1 -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined
  -I${CMAKE_SOURCE_DIR}/bridge/hardware)
set(parser_sources ${CMAKE_SOURCE_DIR}/bridge/hardware/core/nmea.cc)
set(fuzzers "")
foreach(name fuzz_nmea fuzz_thruster_frame)
  add_custom_command(OUTPUT ${CMAKE_BINARY_DIR}/bin/${name}
    COMMAND ${DEVRE_CLANGXX} ${fuzz_flags} ${CMAKE_CURRENT_SOURCE_DIR}/${name}.cc ${parser_sources}
            -o ${CMAKE_BINARY_DIR}/bin/${name}
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${name}.cc ${parser_sources} ${CMAKE_SOURCE_DIR}/bridge/hardware/hardware/nmea.h
    COMMENT "libFuzzer target ${name}")
  list(APPEND fuzzers ${CMAKE_BINARY_DIR}/bin/${name})
endforeach()
add_custom_target(devre_fuzzers ALL DEPENDS ${fuzzers})
add_test(NAME fuzz_short COMMAND ${CMAKE_COMMAND}
  -DFUZZ_DIR=${CMAKE_BINARY_DIR}/bin -DCORPUS=${CMAKE_CURRENT_SOURCE_DIR}/corpus -DWORK=${CMAKE_CURRENT_BINARY_DIR}/work
  -DSECONDS=10 -P ${CMAKE_CURRENT_SOURCE_DIR}/run_fuzzers.cmake)
set_tests_properties(fuzz_short PROPERTIES TIMEOUT 120)
