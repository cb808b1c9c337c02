# OpenCV from Debian's per-module packages (libopencv-core-dev, -imgproc-dev). Not the codec module:
# PNG goes through libpng (components/image), which spares every process about 120 libraries.
# Debian ships OpenCVConfig.cmake only in the libopencv-dev meta-package, which pulls in about
# 190 packages (Qt, VTK, MPI) that DEVRE does not use, so the two modules are found directly.
# Defines the imported target devre::opencv.
find_path(DEVRE_OPENCV_INCLUDE_DIR opencv2/core.hpp PATH_SUFFIXES opencv4 REQUIRED)
set(_devre_opencv_libs)
foreach(module core imgproc)
  find_library(DEVRE_OPENCV_${module}_LIBRARY NAMES opencv_${module} REQUIRED)
  list(APPEND _devre_opencv_libs ${DEVRE_OPENCV_${module}_LIBRARY})
endforeach()
add_library(devre::opencv INTERFACE IMPORTED)
set_target_properties(devre::opencv PROPERTIES
  INTERFACE_INCLUDE_DIRECTORIES ${DEVRE_OPENCV_INCLUDE_DIR}
  INTERFACE_LINK_LIBRARIES "${_devre_opencv_libs}")
message(STATUS "OpenCV modules: ${_devre_opencv_libs}")
