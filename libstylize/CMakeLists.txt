add_library(mien_stylize
  src/gradient_domain.cpp
  src/long_edges.cpp
  src/portrait_filter.cpp
  src/portrait_metrics.cpp)
add_library(mien::stylize ALIAS mien_stylize)
target_include_directories(mien_stylize PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                     $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# The filter knows nothing of faces: it links the core and OpenCV only.
target_link_libraries(mien_stylize PUBLIC mien::core opencv_core opencv_imgproc)
