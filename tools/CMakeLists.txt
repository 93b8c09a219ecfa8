add_library(mien_cli STATIC common/cli.cpp common/option_groups.cpp common/portrait_options.cpp common/plot.cpp common/draw.cpp
  common/shard.cpp common/sheet.cpp common/report_header.cpp)
target_include_directories(mien_cli PUBLIC common)
# One object per file (not a unity batch): a tool then links only the helpers it calls, and with
# them only the libraries they need (mien-stylize: neither Ceres nor the detector; see below).
set_target_properties(mien_cli PROPERTIES UNITY_BUILD OFF)
target_link_libraries(mien_cli PUBLIC mien::asm mien::fap mien::stylize mien::portrait Boost::program_options nlohmann_json::nlohmann_json opencv_imgproc)

function(mien_tool name)
  add_executable(${name} ${ARGN})
  # Only the libraries a tool calls are loaded at its start (each costs every run; mien-stylize,
  # without the landmarker's Ceres and the detector, starts in 21 ms instead of 45 ms).
  target_link_options(${name} PRIVATE -Wl,--as-needed)
  target_link_libraries(${name} PRIVATE mien_cli nlohmann_json::nlohmann_json)
endfunction()

mien_tool(mien-asm-train mien-asm-train/main.cpp)
mien_tool(mien-asm-fit mien-asm-fit/main.cpp)
mien_tool(mien-eval mien-eval/main.cpp mien-eval/landmarks.cpp mien-eval/warp.cpp
  mien-eval/warp_part.cpp mien-eval/ced.cpp mien-eval/portrait.cpp)
mien_tool(mien-fap-learn mien-fap-learn/main.cpp mien-fap-learn/saved_landmarks.cpp)
mien_tool(mien-stylize mien-stylize/main.cpp)
mien_tool(mien-portrait mien-portrait/main.cpp mien-portrait/outputs.cpp)

# Installed beside the libraries, with a man page each made from its --help and --version by
# Debian's help2man (when it is present; scripts/setup.sh installs it).
set(mien_tools mien-asm-train mien-asm-fit mien-eval mien-fap-learn mien-stylize mien-portrait)
set(summary_mien-asm-train "train a 68-point Active Shape Model from annotated faces")
set(summary_mien-asm-fit "find facial landmarks with an Active Shape Model")
set(summary_mien-eval "evaluate landmarks (NME, CED, AUC), expression warps and portraits")
set(summary_mien-fap-learn "learn FAP expression tables from a labelled expression set")
set(summary_mien-stylize "render a photo as a gradient-domain portrait")
set(summary_mien-portrait "portraits with expressions from one neutral photo")
install(TARGETS ${mien_tools} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
find_program(HELP2MAN help2man)
if(HELP2MAN)
  set(pages)
  foreach(tool ${mien_tools})
    set(page ${CMAKE_CURRENT_BINARY_DIR}/man/${tool}.1)
    add_custom_command(OUTPUT ${page}
      COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_CURRENT_BINARY_DIR}/man
      COMMAND ${HELP2MAN} --no-info --section 1 --source mien --name "${summary_${tool}}"
              --output ${page} $<TARGET_FILE:${tool}>
      DEPENDS ${tool} VERBATIM)
    list(APPEND pages ${page})
  endforeach()
  add_custom_target(man_pages ALL DEPENDS ${pages})
  install(FILES ${pages} DESTINATION ${CMAKE_INSTALL_MANDIR}/man1)
endif()
