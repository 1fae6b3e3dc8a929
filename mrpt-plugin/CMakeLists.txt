# The project's library (core algorithms + MRPT adaptors) and the MRPT plugin.

set(PLACEREC_SOURCES
  src/app/CommandLine.cpp
  src/app/ProgressBar.cpp
  src/app/StopSignals.cpp
  src/app/ShareDirectory.cpp
  src/bow/NearestCentre.cpp
  src/bow/StreamWords.cpp
  src/bow/Vocabulary.cpp
  src/bow/VocabularyTree.cpp
  src/core/BeamTable.cpp
  src/core/FrameGrouper.cpp
  src/core/GroundClusters.cpp
  src/core/LidarCloud.cpp
  src/core/PointGrid.cpp
  src/core/PoseInformation.cpp
  src/core/RigidTransform.cpp
  src/core/SweepDeskew.cpp
  src/core/Trajectory.cpp
  src/config/AppConfig.cpp
  src/config/IniSyntax.cpp
  src/config/OptionsBase.cpp
  src/eval/Evaluation.cpp
  src/eval/RunFolder.cpp
  src/fabmap/AppearanceVector.cpp
  src/fabmap/ChowLiuTree.cpp
  src/fabmap/DenseFabMap1.cpp
  src/fabmap/FabMap.cpp
  src/fabmap/FabMapModel.cpp
  src/fabmap/FabMapTerms.cpp
  src/fabmap/InvertedIndexFabMap2.cpp
  src/fabmap/NewPlaceLikelihood.cpp
  src/features/LocalShape.cpp
  src/features/SiftExtractor.cpp
  src/features/SiftScales.cpp
  src/features/StereoMatcher.cpp
  src/features/VdLsdExtractor.cpp
  src/io/AtomicFile.cpp
  src/io/StagedFolder.cpp
  src/io/SweepDeskewQueue.cpp
  src/io/ChecksummedFile.cpp
  src/io/CloudFiles.cpp
  src/io/DriveReader.cpp
  src/io/FrameSelector.cpp
  src/io/JpegErrors.cpp
  src/io/KittiFiles.cpp
  src/io/LidarAdaptor.cpp
  src/io/MotionAdaptor.cpp
  src/io/NeighbourSweeps.cpp
  src/io/PclCloudFiles.cpp
  src/io/PcdHeaderCheck.cpp
  src/io/PlyCloudFile.cpp
  src/io/RawlogBreak.cpp
  src/io/GzFileStream.cpp
  src/io/RawlogReader.cpp
  src/io/RawlogWriter.cpp
  src/io/StereoAdaptor.cpp
  src/io/TumFile.cpp
  src/obs/CObservationAppearance.cpp
  src/pipeline/LoopDetector.cpp
  src/pipeline/ModelFiles.cpp
  src/pipeline/TrajectoryError.cpp
  src/verify/DescriptorDistances.cpp
  src/verify/FreeSpace.cpp
  src/verify/GeometricVerifier.cpp
  src/verify/MatchesAtPose.cpp
  src/verify/NearestInRows.cpp
  src/verify/PreparedScanCache.cpp
  src/verify/ProjectionVerifier.cpp
  src/verify/ScanCheck.cpp
  src/verify/ScanRefinement.cpp
  src/verify/ScanRegistration.cpp
  src/verify/SlideRival.cpp
  src/verify/TranslationProfile.cpp
  src/verify/TwoWayAgreement.cpp
)

add_library(placerec SHARED ${PLACEREC_SOURCES})
add_library(placerec::placerec ALIAS placerec)
target_compile_features(placerec PUBLIC cxx_std_17)
target_include_directories(placerec PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(placerec
  PUBLIC mrpt::obs mrpt::maps mrpt::topography Eigen3::Eigen
         opencv_core
  PRIVATE mrpt::vision opencv_imgproc opencv_imgcodecs opencv_calib3d opencv_features2d)

# OpenMP spreads feature extraction over the cores.
find_package(OpenMP REQUIRED)
target_link_libraries(placerec PRIVATE OpenMP::OpenMP_CXX)

# io/JpegErrors.cpp: libjpeg's error manager; it finds libjpeg's own
# jpeg_std_error with dlsym.
find_package(JPEG REQUIRED)
target_link_libraries(placerec PRIVATE JPEG::JPEG ${CMAKE_DL_LIBS})
# io/GzFileStream.cpp: rawlogs read through zlib (gzoffset for progress).
find_package(ZLIB REQUIRED)
target_link_libraries(placerec PRIVATE ZLIB::ZLIB)

# PCL is private: only PclCloudFiles.cpp includes it.
target_link_libraries(placerec PRIVATE PkgConfig::PCL_IO)
target_compile_options(placerec PRIVATE -Wall -Wextra)
set_target_properties(placerec PROPERTIES
  VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR})

# The pose graph and MRPT graph-SLAM integration: its own library, so that
# only the programs that build graphs link mrpt-graphslam (and, through it,
# MRPT's GUI and OpenGL).
add_library(placerec_slam SHARED
  src/slam/DriveLoopCloser.cpp
  src/slam/DrivePoseGraph.cpp
  src/slam/PlaceRecognitionERD.cpp
  src/slam/PoseGraph.cpp
)
add_library(placerec::placerec_slam ALIAS placerec_slam)
target_link_libraries(placerec_slam PUBLIC placerec mrpt::graphslam)
target_compile_options(placerec_slam PRIVATE -Wall -Wextra)
set_target_properties(placerec_slam PROPERTIES
  VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR})

# The drive simulator: its own library, so that only the programs that
# simulate link MRPT's OpenGL (off-screen EGL rendering).
add_library(placerec_sim SHARED
  src/sim/Daylight.cpp
  src/sim/DriveSimulator.cpp
  src/sim/LidarSimulator.cpp
  src/sim/OutsideRegion.cpp
  src/sim/RayCaster.cpp
  src/sim/RoadMap.cpp
  src/sim/Route.cpp
  src/sim/RoutePlan.cpp
  src/sim/SceneChanges.cpp
  src/sim/SensorRig.cpp
  src/sim/StereoRenderer.cpp
  src/sim/StreetNetwork.cpp
  src/sim/Textures.cpp
  src/sim/World.cpp
  src/sim/WorldMap.cpp
)
add_library(placerec::placerec_sim ALIAS placerec_sim)
target_link_libraries(placerec_sim PUBLIC placerec mrpt::opengl
  PRIVATE opencv_imgproc opencv_imgcodecs OpenMP::OpenMP_CXX)
target_compile_options(placerec_sim PRIVATE -Wall -Wextra)
set_target_properties(placerec_sim PROPERTIES
  VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR})

# The plugin: a module MRPT's loadPluginModules() dlopen()s; loading it
# registers the project's serializable classes.
add_library(placerec_mrpt_plugin MODULE plugin/PlaceRecPlugin.cpp)
target_link_libraries(placerec_mrpt_plugin PRIVATE placerec)
set_target_properties(placerec_mrpt_plugin PROPERTIES
  BUILD_RPATH "${CMAKE_BINARY_DIR}/lib"
  INSTALL_RPATH "${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_LIBDIR}")

# Exported CMake package: find_package(placerec) gives placerec::placerec.
if(PLACEREC_SANITIZE)
  # A program that links an instrumented library must link the runtime.
  target_link_options(placerec INTERFACE -fsanitize=address,undefined)
endif()
install(TARGETS placerec placerec_sim placerec_slam EXPORT placerecTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(TARGETS placerec_mrpt_plugin LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT placerecTargets NAMESPACE placerec::
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/placerec)
include(CMakePackageConfigHelpers)
configure_package_config_file(placerecConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/placerecConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/placerec)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/placerecConfigVersion.cmake
  COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/placerecConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/placerecConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/placerec)
