add_library(mien_asm
  src/asm_model_io.cpp
  src/bilinear_span.cpp
  src/box_io.cpp
  src/cascade.cpp
  src/cascade_train.cpp
  src/descriptor_hog.cpp
  src/descriptor_normal.cpp
  src/descriptor_patch.cpp
  src/descriptor_table.cpp
  src/detector.cpp
  src/fit.cpp
  src/fit_score.cpp
  src/imglab_io.cpp
  src/list_io.cpp
  src/landmark_evaluation.cpp
  src/landmarker.cpp
  src/metrics.cpp
  src/procrustes.cpp
  src/profile.cpp
  src/profile_statistics.cpp
  src/pts_io.cpp
  src/scheme.cpp
  src/shape.cpp
  src/shape_fit_robust.cpp
  src/shape_model.cpp
  src/similarity.cpp
  src/train.cpp
  src/train_part.cpp
  src/train_part_io.cpp
  src/train_samples.cpp
  src/working_frame.cpp)

add_library(mien::asm ALIAS mien_asm)
target_include_directories(mien_asm PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                     $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(mien_asm
  PUBLIC mien::core opencv_core opencv_imgproc opencv_objdetect Eigen3::Eigen
  PRIVATE Ceres::ceres tinyxml2::tinyxml2)
target_compile_definitions(mien_asm PRIVATE MIEN_CASCADE_DIR="${MIEN_CASCADE_DIR}")
