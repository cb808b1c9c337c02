# PNG files through libpng (no OpenCV codec module: see include/devre/image/png.h). No DDS.
find_package(PNG REQUIRED)
add_library(devre_image STATIC png.cc)
target_include_directories(devre_image PUBLIC include)
target_link_libraries(devre_image PUBLIC devre::opencv PRIVATE PNG::PNG devre_warnings)
