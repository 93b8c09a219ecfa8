# mien::core: what every library shares and nothing about faces (errors, files, YAML, threads,
# images, digests, provenance). Everything else of the project links it; it links no part of it.
add_library(mien_core
  src/atomic_file.cpp
  src/digest.cpp
  src/error.cpp
  src/image_header.cpp
  src/image_io.cpp
  src/jpeg_check.cpp
  src/parallel.cpp
  src/png_check.cpp
  src/provenance.cpp
  src/staged_folder.cpp
  src/temp_cleanup.cpp
  src/text_lines.cpp
  src/yaml_file.cpp
  src/yaml_syntax.cpp)
add_library(mien::core ALIAS mien_core)
target_include_directories(mien_core PUBLIC include)
# libyaml checks YAML syntax before OpenCV's parser sees a file (yaml_syntax.hpp).
find_package(PkgConfig REQUIRED)
pkg_check_modules(YAML REQUIRED IMPORTED_TARGET yaml-0.1)
# zlib inflates a PNG's image data to check it is whole before libpng sees it (png_check.hpp).
find_package(ZLIB REQUIRED)
target_link_libraries(mien_core
  PUBLIC opencv_core Eigen3::Eigen Threads::Threads
  PRIVATE opencv_imgcodecs PkgConfig::YAML ZLIB::ZLIB)
