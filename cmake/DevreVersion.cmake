# devre_version: the library behind `devre --version` (devre/runtime/version.h). Its source is
# written at every build by DevreVersionStamp.cmake, so the binary names the commit it was built
# from even when nothing else changed since the last build.
set(DEVRE_VERSION_CC ${CMAKE_BINARY_DIR}/generated/devre_version.cc)
set(_stamp_args -DSOURCE_DIR=${CMAKE_SOURCE_DIR} -DOUT=${DEVRE_VERSION_CC} -DVERSION=${PROJECT_VERSION}
    -P ${CMAKE_CURRENT_LIST_DIR}/DevreVersionStamp.cmake)
execute_process(COMMAND ${CMAKE_COMMAND} ${_stamp_args})  # so that the file exists at configure time
add_custom_target(devre_version_stamp
  COMMAND ${CMAKE_COMMAND} ${_stamp_args}
  BYPRODUCTS ${DEVRE_VERSION_CC}
  COMMENT "Stamping the version with the git commit"
  VERBATIM)
add_library(devre_version STATIC ${DEVRE_VERSION_CC})
add_dependencies(devre_version devre_version_stamp)
target_include_directories(devre_version PUBLIC ${CMAKE_SOURCE_DIR}/components/runtime/include)
