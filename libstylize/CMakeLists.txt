add_library(mien_stylize
  src/gradient_domain.cpp
  src/long_edges.cpp
  src/portrait_filter.cpp)
add_library(mien::stylize ALIAS mien_stylize)
target_include_directories(mien_stylize PUBLIC include)
# Only the error types are shared with libasm (header-only); libstylize knows nothing of faces.
target_include_directories(mien_stylize PRIVATE ${CMAKE_SOURCE_DIR}/libasm/include)
target_link_libraries(mien_stylize PUBLIC opencv_core opencv_imgproc)
