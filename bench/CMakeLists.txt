add_executable(mien_bench_asm bench_asm.cpp)
target_link_libraries(mien_bench_asm PRIVATE mien::asm benchmark::benchmark opencv_imgcodecs)
target_compile_definitions(mien_bench_asm PRIVATE MIEN_SOURCE_DIR="${MIEN_SOURCE_DIR}")

add_executable(mien_bench_stylize bench_stylize.cpp)
target_link_libraries(mien_bench_stylize PRIVATE mien::stylize mien::fap benchmark::benchmark
  opencv_imgcodecs opencv_photo)
target_compile_definitions(mien_bench_stylize PRIVATE MIEN_SOURCE_DIR="${MIEN_SOURCE_DIR}")

add_executable(mien_bench_pipeline bench_pipeline.cpp)
target_link_libraries(mien_bench_pipeline PRIVATE mien::fap mien::stylize benchmark::benchmark
  opencv_imgcodecs)
target_compile_definitions(mien_bench_pipeline PRIVATE MIEN_SOURCE_DIR="${MIEN_SOURCE_DIR}")
