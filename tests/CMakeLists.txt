include(GoogleTest)

add_library(mien_test_support STATIC support/synthetic.cpp support/stars.cpp support/shipped.cpp)
target_include_directories(mien_test_support PUBLIC support)
target_link_libraries(mien_test_support PUBLIC mien::asm mien::fap GTest::gtest opencv_imgcodecs)
target_compile_definitions(mien_test_support PUBLIC MIEN_SOURCE_DIR="${MIEN_SOURCE_DIR}")

# One unit-test program per library (tests/unit/<lib>/test_<source>.cpp), linking that library,
# and one ctest test per program (unit.<lib>): run whole, the 190 unit tests take 9 s of one core
# in Release, where one process per test (gtest_discover_tests) took 98 s, nearly all of it
# starting processes (loading OpenCV's image codecs and their libraries) and loading the same
# fixtures again; under the sanitizers twice that. One test alone: the program's --gtest_filter.
function(mien_unit_tests name folder)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/unit/${folder}/test_*.cpp)
  add_executable(${name} ${sources})
  target_link_libraries(${name} PRIVATE mien_test_support GTest::gtest_main ${ARGN})
  add_test(NAME unit.${folder} COMMAND ${name} --gtest_brief=1)
  set_tests_properties(unit.${folder} PROPERTIES LABELS unit TIMEOUT 600)
endfunction()

# zlib and libpng: the image tests make PNG files by hand (checksums, compressed image data, the
# layouts OpenCV never writes).
find_package(ZLIB REQUIRED)
find_package(PNG REQUIRED)
mien_unit_tests(mien_core_tests core mien::core ZLIB::ZLIB PNG::PNG)
mien_unit_tests(mien_asm_tests asm mien::asm)
mien_unit_tests(mien_fap_tests fap mien::fap)
mien_unit_tests(mien_stylize_tests stylize mien::stylize)
mien_unit_tests(mien_portrait_tests portrait mien::portrait)
mien_unit_tests(mien_tools_tests tools mien_cli)

# The real-data tests (label data; they skip without MIEN_DATA). The sanitizer tree leaves them
# out (scripts/sanitize_build.sh): they are too slow under ASan, and not compiling them there
# keeps CI short.
option(MIEN_BUILD_DATA_TESTS "Build the real-data tests" ON)
if(MIEN_BUILD_DATA_TESTS)
  add_executable(mien_data_tests data/test_helen_asm.cpp data/test_formats_data.cpp
    data/test_fap_data.cpp data/test_mu_data.cpp data/test_texture_data.cpp
    data/test_portrait_data.cpp data/test_mouth_data.cpp data/test_every_face_data.cpp)
  target_link_libraries(mien_data_tests PRIVATE mien_test_support mien::fap mien::stylize
    GTest::gtest_main)
  gtest_discover_tests(mien_data_tests PROPERTIES LABELS data DISCOVERY_TIMEOUT 60)
endif()

add_test(NAME cli.asm_tools COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_asm_tools.sh
  $<TARGET_FILE_DIR:mien-asm-fit> ${CMAKE_SOURCE_DIR})
set_tests_properties(cli.asm_tools PROPERTIES LABELS cli TIMEOUT 300)

add_test(NAME cli.fap_portrait_tools COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_fap_portrait_tools.sh
  $<TARGET_FILE_DIR:mien-portrait> ${CMAKE_SOURCE_DIR})
set_tests_properties(cli.fap_portrait_tools PROPERTIES LABELS cli TIMEOUT 300)

add_test(NAME cli.reliability COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_reliability.sh
  $<TARGET_FILE_DIR:mien-portrait> ${CMAKE_SOURCE_DIR})
set_tests_properties(cli.reliability PROPERTIES LABELS cli TIMEOUT 300)

add_test(NAME cli.options_doc COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_options_doc.sh
  $<TARGET_FILE_DIR:mien-portrait> ${CMAKE_SOURCE_DIR})
set_tests_properties(cli.options_doc PROPERTIES LABELS cli TIMEOUT 120)

add_test(NAME data.experiments COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/data/test_experiments.sh
  $<TARGET_FILE_DIR:mien-portrait> ${CMAKE_SOURCE_DIR})
# The longest test (about 2 minutes) starts first, so that the others run beside it rather than
# after it (a clean build has no timing history for ctest to order by).
set_tests_properties(data.experiments PROPERTIES LABELS data TIMEOUT 600 COST 10000)
if(MIEN_SANITIZE OR MIEN_FUZZ)
  # Under ASan and UBSan (scripts/test.sh --sanitize --all) it runs about five times longer.
  set_tests_properties(data.experiments PROPERTIES TIMEOUT 3600)
endif()

add_test(NAME data.shards COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/data/test_shards_data.sh
  $<TARGET_FILE_DIR:mien-asm-train> ${CMAKE_SOURCE_DIR})
set_tests_properties(data.shards PROPERTIES LABELS data TIMEOUT 300)

# The installation: cmake --install into a temporary prefix and a consumer project built against
# it. Not in the sanitizer tree: its static, instrumented libraries are not what is installed.
if(BUILD_SHARED_LIBS AND NOT MIEN_SANITIZE AND NOT MIEN_FUZZ)
  add_test(NAME cli.install COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install/test_install.sh
    ${CMAKE_BINARY_DIR} ${CMAKE_SOURCE_DIR})
  set_tests_properties(cli.install PROPERTIES LABELS cli TIMEOUT 300)
endif()

add_test(NAME cli.shards COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_shards.sh
  $<TARGET_FILE_DIR:mien-portrait> ${CMAKE_SOURCE_DIR})
set_tests_properties(cli.shards PROPERTIES LABELS cli TIMEOUT 300)
