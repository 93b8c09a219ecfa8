# mien::core: what every library shares and nothing about faces (errors, files, YAML, threads,
# images, digests, provenance). Everything else of the project links it; it links no part of it.
add_library(mien_core
  src/atomic_file.cpp
  src/digest.cpp
  src/error.cpp
  src/exact_sum.cpp
  src/exif_orientation.cpp
  src/image_buffers.cpp
  src/image_codecs.cpp
  src/image_header.cpp
  src/image_io.cpp
  src/jpeg_check.cpp
  src/jpeg_codec.cpp
  src/opencv_codecs.cpp
  src/parallel.cpp
  src/png_check.cpp
  src/png_codec.cpp
  src/provenance.cpp
  src/shipped_files.cpp
  src/staged_folder.cpp
  src/temp_cleanup.cpp
  src/statistics.cpp
  src/text_lines.cpp
  src/xml_text.cpp
  src/version.cpp
  src/yaml_file.cpp
  src/yaml_syntax.cpp)
add_library(mien::core ALIAS mien_core)
set_source_files_properties(src/version.cpp PROPERTIES COMPILE_DEFINITIONS
  "MIEN_VERSION=\"${PROJECT_VERSION}\";MIEN_GIT_COMMIT=\"${MIEN_GIT_COMMIT}\"")
# One file each (not batched in the unity build): a new commit recompiles only version.cpp.
set_source_files_properties(src/version.cpp src/shipped_files.cpp PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
target_include_directories(mien_core PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                            $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# Where an installation keeps share/mien, relative to its library and program folders
# (shipped_files.hpp finds the shipped models from there, so an installed tree can move).
file(RELATIVE_PATH lib_to_share "${CMAKE_INSTALL_FULL_LIBDIR}" "${CMAKE_INSTALL_FULL_DATADIR}/mien")
file(RELATIVE_PATH bin_to_share "${CMAKE_INSTALL_FULL_BINDIR}" "${CMAKE_INSTALL_FULL_DATADIR}/mien")
set_source_files_properties(src/shipped_files.cpp PROPERTIES COMPILE_DEFINITIONS
  "MIEN_SOURCE_DIR=\"${MIEN_SOURCE_DIR}\";MIEN_LIB_TO_SHARE=\"${lib_to_share}\";MIEN_BIN_TO_SHARE=\"${bin_to_share}\"")
# libyaml checks YAML syntax before OpenCV's parser sees a file (yaml_syntax.hpp).
find_package(PkgConfig REQUIRED)
pkg_check_modules(YAML REQUIRED IMPORTED_TARGET yaml-0.1)
# zlib inflates a PNG's image data to check it is whole before libpng sees it (png_check.hpp).
find_package(ZLIB REQUIRED)
# PNG and JPEG are read and written with libpng and libjpeg (image_codecs.hpp); OpenCV's
# imgcodecs, for every other format, is a module opened only when such a file is read: linked,
# it would cost every process 0.16 s of loading its 140 libraries.
find_package(PNG REQUIRED)
find_package(JPEG REQUIRED)
add_library(mien_opencv_codecs MODULE src/opencv_codecs_module.cpp)
target_link_libraries(mien_opencv_codecs PRIVATE opencv_core opencv_imgcodecs)
target_compile_definitions(mien_core PRIVATE
  MIEN_CODECS_MODULE_BUILT="$<TARGET_FILE:mien_opencv_codecs>")
add_dependencies(mien_core mien_opencv_codecs)
target_link_libraries(mien_core
  PUBLIC opencv_core Eigen3::Eigen Threads::Threads
  PRIVATE PNG::PNG JPEG::JPEG PkgConfig::YAML ZLIB::ZLIB ${CMAKE_DL_LIBS})
