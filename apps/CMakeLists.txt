# Thin executables around app classes that tests drive directly: each app
# NAME lives in NAME/ as NAMEApp.{h,cpp} (a static library the tests link)
# and main.cpp, and installs as placerec-NAME.
function(placerec_add_app name class)
  add_library(placerec_${name}_app STATIC ${name}/${class}.cpp ${ARGN})
  target_include_directories(placerec_${name}_app PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/${name})
  target_link_libraries(placerec_${name}_app PUBLIC placerec)
  target_compile_options(placerec_${name}_app PRIVATE -Wall -Wextra)
  add_executable(placerec-${name} ${name}/main.cpp)
  target_link_libraries(placerec-${name} PRIVATE placerec_${name}_app)
  install(TARGETS placerec-${name} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endfunction()

# The pictures the apps write (OpenCV drawing, PNG).
add_library(placerec_plots STATIC plots/TrajectoryPlot.cpp plots/ChartPlot.cpp plots/BgrImage.cpp)
target_include_directories(placerec_plots PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/plots)
target_link_libraries(placerec_plots PUBLIC placerec PRIVATE opencv_imgproc opencv_imgcodecs)
target_compile_options(placerec_plots PRIVATE -Wall -Wextra)

placerec_add_app(detect DetectApp detect/FabMapStage.cpp detect/LoopTables.cpp)
target_link_libraries(placerec_detect_app PUBLIC placerec_slam PRIVATE placerec_plots)
placerec_add_app(eval EvalApp eval/EvalReport.cpp)
target_link_libraries(placerec_eval_app PRIVATE placerec_plots)
placerec_add_app(train TrainApp)
placerec_add_app(match MatchApp match/InlierTruth.cpp match/InlierDrawing.cpp match/KeypointRepeatability.cpp)
target_link_libraries(placerec_match_app PRIVATE placerec_plots opencv_imgproc)
placerec_add_app(graphslam GraphSlamApp)
target_link_libraries(placerec_graphslam_app PUBLIC placerec_slam)
placerec_add_app(trial TrialApp)
target_link_libraries(placerec_trial_app PUBLIC placerec_detect_app placerec_eval_app placerec_rawlog_tool
  PRIVATE placerec_plots)

# placerec-viewer: what it draws (no wxWidgets: tested and benchmarked
# headless), then the window.
add_library(placerec_viewer_model STATIC viewer/ViewerModel.cpp viewer/LoopInspector.cpp viewer/Scene3D.cpp)
target_include_directories(placerec_viewer_model PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/viewer)
target_link_libraries(placerec_viewer_model PUBLIC placerec placerec_plots mrpt::opengl PRIVATE opencv_imgproc)
target_compile_options(placerec_viewer_model PRIVATE -Wall -Wextra)
find_package(wxWidgets REQUIRED COMPONENTS gl core base)
find_package(mrpt-gui REQUIRED)
find_package(OpenGL REQUIRED)
add_executable(placerec-viewer viewer/ViewerApp.cpp)
target_include_directories(placerec-viewer PRIVATE ${wxWidgets_INCLUDE_DIRS})
target_compile_definitions(placerec-viewer PRIVATE ${wxWidgets_DEFINITIONS})
target_compile_options(placerec-viewer PRIVATE ${wxWidgets_CXX_FLAGS} -Wall -Wextra)
target_link_libraries(placerec-viewer PRIVATE placerec_viewer_model mrpt::gui ${wxWidgets_LIBRARIES} OpenGL::GL
  opencv_imgproc)
install(TARGETS placerec-viewer RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
