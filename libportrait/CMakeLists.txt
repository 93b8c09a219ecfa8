# mien::portrait: the product's pipeline as one library call (photo -> landmarks -> expressions ->
# portraits), used by mien-portrait and by the pipeline benchmark alike. It only composes the
# other libraries; none of them links it.
add_library(mien_portrait src/pipeline.cpp)
add_library(mien::portrait ALIAS mien_portrait)
target_include_directories(mien_portrait PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                     $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(mien_portrait PUBLIC mien::asm mien::fap mien::stylize mien::core)
