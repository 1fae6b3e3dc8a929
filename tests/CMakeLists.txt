# Unit, end-to-end and packaging tests. Tests find their data through
# compile definitions, never the working directory.
find_package(GTest REQUIRED)
include(GoogleTest)

set(MRPT_DATASETS_DIR /usr/share/mrpt/datasets)
if(NOT EXISTS ${MRPT_DATASETS_DIR}/test_velodyne_VLP16.rawlog)
  message(FATAL_ERROR "Debian package mrpt-common is missing (${MRPT_DATASETS_DIR}); "
                      "run share/scripts/install-deps.sh")
endif()

set(PLACEREC_TEST_DEFINITIONS
  PLACEREC_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
  PLACEREC_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  PLACEREC_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}"
  PLACEREC_PLUGIN_PATH="$<TARGET_FILE:placerec_mrpt_plugin>"
  MRPT_DATASETS_DIR="${MRPT_DATASETS_DIR}"
  PLACEREC_SAMPLE_RAWLOG="${CMAKE_BINARY_DIR}/share/placerec/sample/kitti00_4frames.rawlog"
  PLACEREC_SIM_SAMPLE_RAWLOG="${CMAKE_BINARY_DIR}/share/placerec/sample/urban/drive.rawlog")

add_executable(placerec_unittests
  unit/AtomicFile_unittest.cpp
  unit/StagedFolder_unittest.cpp
  unit/SweepDeskew_unittest.cpp
  unit/BeamTable_unittest.cpp
  unit/ChowLiuTree_unittest.cpp
  unit/CloudFiles_unittest.cpp
  unit/CommandLine_unittest.cpp
  unit/Evaluation_unittest.cpp
  unit/DescriptorDistances_unittest.cpp
  unit/DriveReader_unittest.cpp
  unit/FabMap_unittest.cpp
  unit/FabMapModel_unittest.cpp
  unit/FrameGrouper_unittest.cpp
  unit/GeometricVerifier_unittest.cpp
  unit/InlierTruth_unittest.cpp
  unit/KittiFiles_unittest.cpp
  unit/LoopFusion_unittest.cpp
  unit/LidarAdaptor_unittest.cpp
  unit/MotionAdaptor_unittest.cpp
  unit/NewPlaceLikelihood_unittest.cpp
  unit/NeighbourSweeps_unittest.cpp
  unit/FrameSelector_unittest.cpp
  unit/NearestInRows_unittest.cpp
  unit/ObservationAppearance_unittest.cpp
  unit/Options_unittest.cpp
  unit/PoseGraph_unittest.cpp
  unit/PoseInformation_unittest.cpp
  unit/RobustLoopClosure_unittest.cpp
  unit/TrajectoryError_unittest.cpp
  unit/RawlogReader_unittest.cpp
  unit/FreeSpace_unittest.cpp
  unit/GroundClusters_unittest.cpp
  unit/ScanRegistration_unittest.cpp
  unit/SiftStereo_unittest.cpp
  unit/SceneChanges_unittest.cpp
  unit/Simulator_unittest.cpp
  unit/SlideRival_unittest.cpp
  unit/StereoDepthTruth_unittest.cpp
  unit/StreetNetwork_unittest.cpp
  unit/StereoAdaptor_unittest.cpp
  unit/TranslationProfile_unittest.cpp
  unit/TumFile_unittest.cpp
  unit/TwoWayAgreement_unittest.cpp
  unit/PointGrid_unittest.cpp
  unit/VdLsdExtractor_unittest.cpp
  unit/Vocabulary_unittest.cpp
  unit/ViewerModel_unittest.cpp
  unit/VocabularyTree_unittest.cpp
  e2e/BadInput_e2e.cpp
  e2e/DefaultModel_e2e.cpp
  e2e/DetectApp_e2e.cpp
  e2e/DriveLoopCloser_e2e.cpp
  e2e/Reproducibility_e2e.cpp
  e2e/EvalApp_e2e.cpp
  e2e/GraphSlamDecider_e2e.cpp
  e2e/LoopDetection_e2e.cpp
  e2e/RawlogTools_e2e.cpp
  e2e/RawlogAnnotate_e2e.cpp
  e2e/NeighbourSweeps_e2e.cpp
  e2e/SweepDeskew_e2e.cpp
  e2e/NeighbourHypotheses_e2e.cpp
  e2e/ParallelStreams_e2e.cpp
  e2e/Simulate_e2e.cpp
  e2e/TrainApp_e2e.cpp
  e2e/TreeQuantisation_e2e.cpp
  e2e/TrialApp_e2e.cpp
  e2e/Viewer_e2e.cpp
  TestData.cpp
)
# The tests also reach the library's internal headers (oracle checks of
# kernels that are not public API).
target_include_directories(placerec_unittests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/mrpt-plugin/src)
target_compile_definitions(placerec_unittests PRIVATE ${PLACEREC_TEST_DEFINITIONS})
target_link_libraries(placerec_unittests PRIVATE
  placerec placerec_sim placerec_slam placerec_rawlog_tool placerec_detect_app placerec_eval_app placerec_trial_app placerec_viewer_model placerec_train_app placerec_match_app mrpt::vision
  opencv_imgcodecs opencv_imgproc opencv_features2d GTest::gtest GTest::gtest_main)
add_dependencies(placerec_unittests placerec-rawlog placerec-detect placerec-eval placerec-viewer placerec-train placerec-match placerec-graphslam placerec_share placerec_mrpt_plugin)
gtest_discover_tests(placerec_unittests DISCOVERY_TIMEOUT 120)

# The plugin test links MRPT only, not the project's library: the classes it
# creates must come from the loaded plugin.
add_executable(placerec_plugin_test unit/Plugin_unittest.cpp)
target_compile_definitions(placerec_plugin_test PRIVATE ${PLACEREC_TEST_DEFINITIONS})
target_link_libraries(placerec_plugin_test PRIVATE mrpt::obs GTest::gtest GTest::gtest_main)
add_dependencies(placerec_plugin_test placerec_mrpt_plugin)
gtest_discover_tests(placerec_plugin_test DISCOVERY_TIMEOUT 60)

# Another project finds the installed library with find_package(placerec).
add_test(NAME package.find_package_consumer
  COMMAND ${CMAKE_COMMAND}
    -DPLACEREC_BUILD_DIR=${CMAKE_BINARY_DIR}
    -DCONSUMER_SOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/package-consumer
    -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/package-test
    -P ${CMAKE_CURRENT_SOURCE_DIR}/package-consumer/run_package_test.cmake)

# Benchmarks (Google Benchmark): build/bin/placerec_bench_readers.
if(PLACEREC_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_executable(placerec_bench_readers bench/ReadersBench.cpp TestData.cpp)
  target_include_directories(placerec_bench_readers PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(placerec_bench_readers PRIVATE ${PLACEREC_TEST_DEFINITIONS})
  target_link_libraries(placerec_bench_readers PRIVATE placerec benchmark::benchmark)
  add_dependencies(placerec_bench_readers placerec_share)
  add_executable(placerec_bench_features bench/FeaturesBench.cpp bench/NeighbourhoodBench.cpp TestData.cpp)
  target_include_directories(placerec_bench_features
    PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/mrpt-plugin/src)
  target_compile_definitions(placerec_bench_features PRIVATE ${PLACEREC_TEST_DEFINITIONS})
  target_link_libraries(placerec_bench_features PRIVATE placerec benchmark::benchmark opencv_imgcodecs opencv_imgproc)
  add_executable(placerec_bench_simulator bench/SimulatorBench.cpp TestData.cpp)
  target_include_directories(placerec_bench_simulator PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(placerec_bench_simulator PRIVATE ${PLACEREC_TEST_DEFINITIONS})
  target_link_libraries(placerec_bench_simulator PRIVATE placerec_sim benchmark::benchmark opencv_core)
  add_executable(placerec_bench_detect bench/DetectBench.cpp TestData.cpp)
  target_include_directories(placerec_bench_detect PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(placerec_bench_detect PRIVATE ${PLACEREC_TEST_DEFINITIONS})
  target_link_libraries(placerec_bench_detect PRIVATE placerec placerec_detect_app benchmark::benchmark)
  add_dependencies(placerec_bench_detect placerec-rawlog placerec_share)
  add_executable(placerec_bench_viewer bench/ViewerBench.cpp TestData.cpp)
  target_include_directories(placerec_bench_viewer PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(placerec_bench_viewer PRIVATE ${PLACEREC_TEST_DEFINITIONS})
  target_link_libraries(placerec_bench_viewer PRIVATE placerec_viewer_model benchmark::benchmark opencv_core)
  add_executable(placerec_bench_sift_scales bench/SiftScalesBench.cpp)
  target_link_libraries(placerec_bench_sift_scales PRIVATE placerec opencv_imgcodecs)
  add_executable(placerec_bench_robust_loops bench/RobustLoopsBench.cpp)
  target_link_libraries(placerec_bench_robust_loops PRIVATE placerec placerec_slam)
  add_executable(placerec_bench_loop_closer_scale bench/LoopCloserScaleBench.cpp)
  target_include_directories(placerec_bench_loop_closer_scale PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(placerec_bench_loop_closer_scale PRIVATE placerec placerec_sim placerec_slam)
  add_executable(placerec_bench_fabmap bench/FabMapBench.cpp)
  target_include_directories(placerec_bench_fabmap PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(placerec_bench_fabmap PRIVATE placerec benchmark::benchmark)
endif()
