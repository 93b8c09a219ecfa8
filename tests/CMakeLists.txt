include(GoogleTest)

add_library(mien_test_support STATIC support/synthetic.cpp)
target_include_directories(mien_test_support PUBLIC support)
target_link_libraries(mien_test_support PUBLIC mien::asm mien::fap GTest::gtest opencv_imgcodecs)

add_executable(mien_unit_tests
  unit/test_similarity_procrustes.cpp
  unit/test_shape_model.cpp
  unit/test_shape_fit.cpp
  unit/test_landmark_io.cpp
  unit/test_scheme.cpp
  unit/test_metrics.cpp
  unit/test_asm_synthetic.cpp
  unit/test_fap.cpp
  unit/test_mesh_warp.cpp
  unit/test_expression_set.cpp
  unit/test_gradient_domain.cpp
  unit/test_portrait_filter.cpp)
target_link_libraries(mien_unit_tests PRIVATE mien_test_support mien::fap mien::stylize
  GTest::gtest_main)
gtest_discover_tests(mien_unit_tests PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)

add_executable(mien_data_tests data/test_helen_asm.cpp data/test_formats_data.cpp
  data/test_fap_data.cpp)
target_link_libraries(mien_data_tests PRIVATE mien_test_support mien::fap GTest::gtest_main)
gtest_discover_tests(mien_data_tests PROPERTIES LABELS data DISCOVERY_TIMEOUT 60)

add_test(NAME cli.asm_tools COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_asm_tools.sh
  $<TARGET_FILE_DIR:mien-asm-fit> ${CMAKE_SOURCE_DIR})
set_tests_properties(cli.asm_tools PROPERTIES LABELS cli TIMEOUT 300)

add_test(NAME cli.fap_portrait_tools COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_fap_portrait_tools.sh
  $<TARGET_FILE_DIR:mien-portrait> ${CMAKE_SOURCE_DIR})
set_tests_properties(cli.fap_portrait_tools PROPERTIES LABELS cli TIMEOUT 300)

add_test(NAME data.experiments COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/data/test_experiments.sh
  $<TARGET_FILE_DIR:mien-portrait> ${CMAKE_SOURCE_DIR})
set_tests_properties(data.experiments PROPERTIES LABELS data TIMEOUT 600)
