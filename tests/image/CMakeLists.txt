devre_add_test(png_test SOURCES png_test.cc LIBS devre_image)
