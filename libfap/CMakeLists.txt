add_library(mien_fap
  src/evaluation.cpp
  src/expression_set.cpp
  src/eye_skin.cpp
  src/face_frame.cpp
  src/fap_table.cpp
  src/fap_learn.cpp
  src/fap_table_io.cpp
  src/fapu.cpp
  src/foreshortening.cpp
  src/image_similarity.cpp
  src/mesh.cpp
  src/mu.cpp
  src/labelled_set.cpp
  src/lid_refinement.cpp
  src/meeting_contours.cpp
  src/mouth.cpp
  src/neutral_mouth.cpp
  src/own_teeth.cpp
  src/synthesis.cpp
  src/texture.cpp
  src/texture_apply.cpp
  src/texture_learn.cpp
  src/texture_io.cpp
  src/warp.cpp
  src/warp_evaluation.cpp)
add_library(mien::fap ALIAS mien_fap)
target_include_directories(mien_fap PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                     $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(mien_fap PUBLIC mien::asm mien::core opencv_core opencv_imgproc Eigen3::Eigen)
