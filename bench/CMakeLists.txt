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
