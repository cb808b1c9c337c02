# devre_embed_files(TARGET NAMESPACE ns FILES f...)
#
# Builds a static library TARGET whose single source defines, in namespace ns,
#   const std::vector<EmbeddedFile>& files();   // {name, text} for each file, in the given order
# Written at configure time, and again whenever one of the files changes (they are configure
# dependencies): no build step generates it, so nothing in a build waits for it.
set(DEVRE_EMBED_SCRIPT ${CMAKE_CURRENT_LIST_DIR}/DevreEmbedScript.cmake)

function(devre_embed_files target)
  cmake_parse_arguments(ARG "" "NAMESPACE" "FILES" ${ARGN})
  set(out ${CMAKE_CURRENT_BINARY_DIR}/${target}.cc)
  string(REPLACE ";" "|" files_arg "${ARG_FILES}")
  execute_process(
    COMMAND ${CMAKE_COMMAND} -DOUT=${out} -DNAMESPACE=${ARG_NAMESPACE} "-DFILES=${files_arg}"
            -P ${DEVRE_EMBED_SCRIPT}
    RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "embedding ${target} failed")
  endif()
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${ARG_FILES} ${DEVRE_EMBED_SCRIPT})
  add_library(${target} STATIC ${out})
  target_include_directories(${target} PUBLIC ${CMAKE_SOURCE_DIR}/components/runtime/include)
  set_target_properties(${target} PROPERTIES POSITION_INDEPENDENT_CODE ON)
endfunction()
