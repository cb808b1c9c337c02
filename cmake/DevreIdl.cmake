# devre_generate_idl(TARGET file.idl...)
#
# Runs Debian's fastddsgen (2.3.x, the generator that matches Fast DDS 2.9) on each IDL file and
# builds the generated type support into the static library TARGET. The code goes to the build
# tree only. `-replace` is essential: without it fastddsgen keeps existing files and stale code
# survives an IDL change. Every IDL file is a dependency of every generation step, because the
# files include each other.
find_program(FASTDDSGEN_EXECUTABLE fastddsgen REQUIRED)

function(devre_generate_idl target)
  set(idl_files ${ARGN})
  set(out_dir ${CMAKE_CURRENT_BINARY_DIR}/idl_gen)
  file(MAKE_DIRECTORY ${out_dir})
  set(sources)
  foreach(idl ${idl_files})
    get_filename_component(stem ${idl} NAME_WE)
    get_filename_component(idl_dir ${idl} DIRECTORY)
    set(outs ${out_dir}/${stem}.h ${out_dir}/${stem}.cxx
             ${out_dir}/${stem}PubSubTypes.h ${out_dir}/${stem}PubSubTypes.cxx)
    add_custom_command(
      OUTPUT ${outs}
      COMMAND ${FASTDDSGEN_EXECUTABLE} -replace -d ${out_dir} -I ${idl_dir} ${idl} > ${out_dir}/${stem}.log
      DEPENDS ${idl_files}
      COMMENT "fastddsgen ${stem}.idl"
      VERBATIM)
    list(APPEND sources ${out_dir}/${stem}.cxx ${out_dir}/${stem}PubSubTypes.cxx)
  endforeach()
  add_library(${target} STATIC ${sources})
  target_include_directories(${target} SYSTEM PUBLIC ${out_dir})
  target_link_libraries(${target} PUBLIC fastrtps fastcdr)
  set_target_properties(${target} PROPERTIES POSITION_INDEPENDENT_CODE ON)
endfunction()
