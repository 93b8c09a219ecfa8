# One executable per stage; all share bench_main.cpp (the tools' memory policy).
function(mien_bench name)
  add_executable(${name} bench_main.cpp ${ARGN})
  target_compile_definitions(${name} PRIVATE MIEN_SOURCE_DIR="${MIEN_SOURCE_DIR}")
endfunction()

mien_bench(mien_bench_asm bench_asm.cpp)
target_link_libraries(mien_bench_asm PRIVATE mien::asm benchmark::benchmark opencv_imgcodecs)

mien_bench(mien_bench_stylize bench_stylize.cpp)
target_link_libraries(mien_bench_stylize PRIVATE mien::stylize mien::fap benchmark::benchmark
  opencv_imgcodecs opencv_photo)

mien_bench(mien_bench_pipeline bench_pipeline.cpp)
target_link_libraries(mien_bench_pipeline PRIVATE mien::portrait benchmark::benchmark
  opencv_imgcodecs)

# Whole processes (bench_process.cpp): mien-stylize, and OpenCV's filter as a program of its own.
add_executable(opencv_stylization_process opencv_stylization_process.cpp)
target_link_libraries(opencv_stylization_process PRIVATE opencv_imgcodecs opencv_photo)
mien_bench(mien_bench_process bench_process.cpp)
target_link_libraries(mien_bench_process PRIVATE mien::core benchmark::benchmark)
target_compile_definitions(mien_bench_process PRIVATE
  MIEN_STYLIZE_PROGRAM="$<TARGET_FILE:mien-stylize>"
  OPENCV_STYLIZATION_PROGRAM="$<TARGET_FILE:opencv_stylization_process>")
add_dependencies(mien_bench_process mien-stylize opencv_stylization_process)
