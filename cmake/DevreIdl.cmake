# devre_generate_idl(TARGET file.idl...)
#
# Runs Debian's fastddsgen (2.3.x, the generator that matches Fast DDS 2.9) on the IDL files and
# builds the generated type support into the static library TARGET. The code goes to the build
# tree only. `-replace` is essential: without it fastddsgen keeps existing files and stale code
# survives an IDL change.
#
# The code is generated at configure time, and again when an IDL file changes (they are configure
# dependencies, so the next build re-runs CMake first): no build step generates a header, so no
# library's compile waits for one, and a build starts compiling everything at once. One run for
# all the files: they include each other, so a change to any of them regenerates them all anyway,
# and a run is mostly the Java runtime's start (one run of the 11 files takes 3 s, eleven runs 19 s
# of CPU).
find_program(FASTDDSGEN_EXECUTABLE fastddsgen REQUIRED)

function(devre_generate_idl target)
  set(idl_files ${ARGN})
  set(out_dir ${CMAKE_CURRENT_BINARY_DIR}/idl_gen)
  file(MAKE_DIRECTORY ${out_dir})
  set(sources)
  set(missing FALSE)
  set(key "${FASTDDSGEN_EXECUTABLE}\n")
  foreach(idl ${idl_files})
    get_filename_component(stem ${idl} NAME_WE)
    get_filename_component(idl_dir ${idl} DIRECTORY)
    foreach(out ${stem}.h ${stem}.cxx ${stem}PubSubTypes.h ${stem}PubSubTypes.cxx)
      if(NOT EXISTS ${out_dir}/${out})
        set(missing TRUE)
      endif()
    endforeach()
    list(APPEND sources ${out_dir}/${stem}.cxx ${out_dir}/${stem}PubSubTypes.cxx)
    file(SHA256 ${idl} hash)
    string(APPEND key "${idl} ${hash}\n")
  endforeach()
  set(stamp ${out_dir}/fastddsgen.stamp)
  set(generated "")
  if(EXISTS ${stamp})
    file(READ ${stamp} generated)
  endif()
  if(missing OR NOT generated STREQUAL key)
    list(LENGTH idl_files count)
    message(STATUS "fastddsgen: the type support of ${count} IDL files")
    # The Java runtime's quick start (its first compiler tier only, the serial collector): a
    # generator's run is short, 2.9 s instead of 4.0.
    execute_process(
      COMMAND ${CMAKE_COMMAND} -E env "JAVA_TOOL_OPTIONS=-XX:TieredStopAtLevel=1 -XX:+UseSerialGC"
              ${FASTDDSGEN_EXECUTABLE} -replace -d ${out_dir} -I ${idl_dir} ${idl_files}
      OUTPUT_FILE ${out_dir}/fastddsgen.log ERROR_FILE ${out_dir}/fastddsgen.log
      RESULT_VARIABLE rc)
    if(NOT rc EQUAL 0)
      file(REMOVE ${stamp})
      file(READ ${out_dir}/fastddsgen.log log)
      message(FATAL_ERROR "fastddsgen failed on the IDL files in ${idl_dir}:\n${log}")
    endif()
    file(WRITE ${stamp} "${key}")
  endif()
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${idl_files})
  add_library(${target} STATIC ${sources})
  target_include_directories(${target} SYSTEM PUBLIC ${out_dir})
  target_link_libraries(${target} PUBLIC fastrtps fastcdr)
  set_target_properties(${target} PROPERTIES POSITION_INDEPENDENT_CODE ON)
endfunction()
