# Runs every fuzz target for SECONDS from a copy of its seed corpus; fails on the first crash.
foreach(pair "fuzz_nmea:nmea" "fuzz_thruster_frame:thruster")
  string(REPLACE ":" ";" parts ${pair})
  list(GET parts 0 target)
  list(GET parts 1 corpus)
  file(REMOVE_RECURSE ${WORK}/${corpus})
  file(COPY ${CORPUS}/${corpus} DESTINATION ${WORK})
  execute_process(COMMAND ${FUZZ_DIR}/${target} -max_total_time=${SECONDS} -max_len=512 -print_final_stats=1
                          ${WORK}/${corpus}
                  WORKING_DIRECTORY ${WORK} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  string(REGEX MATCH "stat::number_of_executed_units: *[0-9]+" runs "${err}")
  message(STATUS "${target}: ${runs}")
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${target} failed (exit ${rc}):\n${err}")
  endif()
endforeach()
