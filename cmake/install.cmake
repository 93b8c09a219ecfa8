# Installation (docs/install.md): the libraries with their headers, the tools and their man pages
# (tools/CMakeLists.txt), the shipped models and schemes in share/mien, the docs, and the files a
# consumer finds them by: mienConfig.cmake (find_package(mien)) and mien.pc (pkg-config).
include(CMakePackageConfigHelpers)
set(mien_libraries mien_core mien_asm mien_fap mien_stylize mien_portrait)
foreach(target core asm fap stylize portrait)
  set_target_properties(mien_${target} PROPERTIES EXPORT_NAME ${target})
endforeach()
install(TARGETS ${mien_libraries} EXPORT mienTargets
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# OpenCV's codecs for the formats other than PNG and JPEG, opened by libmien_core beside it.
install(TARGETS mien_opencv_codecs LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
foreach(dir libcore libasm libfap libstylize libportrait)
  install(DIRECTORY ${dir}/include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
endforeach()
set(MIEN_SHARE_DIR ${CMAKE_INSTALL_DATADIR}/mien)
install(DIRECTORY models DESTINATION ${MIEN_SHARE_DIR})
install(DIRECTORY docs/ DESTINATION ${CMAKE_INSTALL_DOCDIR})
install(FILES README.md DESTINATION ${CMAKE_INSTALL_DOCDIR})

set(config_dir ${CMAKE_INSTALL_LIBDIR}/cmake/mien)
install(EXPORT mienTargets NAMESPACE mien:: DESTINATION ${config_dir})
configure_package_config_file(cmake/mienConfig.cmake.in ${CMAKE_BINARY_DIR}/mienConfig.cmake
                              INSTALL_DESTINATION ${config_dir} PATH_VARS MIEN_SHARE_DIR)
write_basic_package_version_file(${CMAKE_BINARY_DIR}/mienConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/mienConfig.cmake ${CMAKE_BINARY_DIR}/mienConfigVersion.cmake
        DESTINATION ${config_dir})
file(RELATIVE_PATH MIEN_PC_TO_PREFIX "${CMAKE_INSTALL_FULL_LIBDIR}/pkgconfig" "${CMAKE_INSTALL_PREFIX}")
configure_file(cmake/mien.pc.in ${CMAKE_BINARY_DIR}/mien.pc @ONLY)
install(FILES ${CMAKE_BINARY_DIR}/mien.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
