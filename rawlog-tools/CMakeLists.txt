# placerec-rawlog: one file per subcommand, the table in RawlogTool.cpp.
add_library(placerec_rawlog_tool STATIC
  RawlogTool.cpp
  ImportKitti.cpp
  ImportClouds.cpp
  Info.cpp
  Annotate.cpp
  Simulate.cpp
)
target_include_directories(placerec_rawlog_tool PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(placerec_rawlog_tool PUBLIC placerec placerec_sim PRIVATE opencv_imgcodecs)
target_compile_options(placerec_rawlog_tool PRIVATE -Wall -Wextra)

add_executable(placerec-rawlog main.cpp)
target_link_libraries(placerec-rawlog PRIVATE placerec_rawlog_tool)
install(TARGETS placerec-rawlog RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
