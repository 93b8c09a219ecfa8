add_library(mien_cli STATIC common/cli.cpp common/option_groups.cpp common/plot.cpp common/draw.cpp
  common/expression_data.cpp common/sheet.cpp)
target_include_directories(mien_cli PUBLIC common)
target_link_libraries(mien_cli PUBLIC mien::asm mien::fap mien::stylize mien::portrait Boost::program_options opencv_imgcodecs opencv_imgproc)
target_compile_definitions(mien_cli PRIVATE MIEN_SOURCE_DIR="${MIEN_SOURCE_DIR}" MIEN_VERSION="${PROJECT_VERSION}")

function(mien_tool name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE mien_cli nlohmann_json::nlohmann_json)
endfunction()

mien_tool(mien-asm-train mien-asm-train/main.cpp)
mien_tool(mien-asm-fit mien-asm-fit/main.cpp)
mien_tool(mien-eval mien-eval/main.cpp mien-eval/landmarks.cpp mien-eval/warp.cpp mien-eval/ced.cpp)
mien_tool(mien-fap-learn mien-fap-learn/main.cpp)
mien_tool(mien-stylize mien-stylize/main.cpp)
mien_tool(mien-portrait mien-portrait/main.cpp)
