add_library(mesoscan_surface integrate.cc mesh.cc relight.cc)
    target_link_libraries(mesoscan_surface PUBLIC mesoscan_geometry mesoscan_io
                              mesoscan_util Eigen3::Eigen PRIVATE opencv_core
                                  opencv_imgcodecs nlohmann_json::nlohmann_json)

        mesoscan_add_test(surface_test SOURCES integrate_test.cc LINKS
                              mesoscan_surface mesoscan_simulation)
