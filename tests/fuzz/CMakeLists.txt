# libFuzzer targets for every reader of user files the project owns, built
# apart from the main build (share/scripts/fuzz.sh configures this folder
# with clang): each target compiles the readers' own sources with
# -fsanitize=fuzzer,address,undefined, so libFuzzer sees their coverage and
# the sanitizers their memory, and links the libraries they call (MRPT,
# PCL) as Debian builds them.
cmake_minimum_required(VERSION 3.16)
project(placerec_fuzz CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "the fuzz targets need clang's libFuzzer (share/scripts/fuzz.sh sets CXX=clang++)")
endif()

find_package(Eigen3 REQUIRED)
find_package(mrpt-poses REQUIRED)
find_package(mrpt-config REQUIRED)
find_package(mrpt-system REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(PCL_IO REQUIRED IMPORTED_TARGET pcl_io)

set(PLACEREC_SRC ${CMAKE_CURRENT_SOURCE_DIR}/../../mrpt-plugin/src)
set(FUZZ_FLAGS -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer -g -O1)

# placerec_fuzz_target(NAME SOURCES...): NAME_fuzz.cpp and the library
# sources its reader needs.
function(placerec_fuzz_target name)
  add_executable(fuzz_${name} ${name}_fuzz.cpp ${ARGN})
  target_include_directories(fuzz_${name} PRIVATE ${PLACEREC_SRC}/../include)
  target_compile_options(fuzz_${name} PRIVATE ${FUZZ_FLAGS})
  target_link_options(fuzz_${name} PRIVATE ${FUZZ_FLAGS})
  target_link_libraries(fuzz_${name} PRIVATE mrpt::poses mrpt::config mrpt::system Eigen3::Eigen)
endfunction()

placerec_fuzz_target(TumFile ${PLACEREC_SRC}/io/TumFile.cpp ${PLACEREC_SRC}/io/AtomicFile.cpp
  ${PLACEREC_SRC}/core/Trajectory.cpp)
placerec_fuzz_target(KittiFiles ${PLACEREC_SRC}/io/KittiFiles.cpp ${PLACEREC_SRC}/io/AtomicFile.cpp
  ${PLACEREC_SRC}/core/LidarCloud.cpp)
placerec_fuzz_target(CloudFiles ${PLACEREC_SRC}/io/CloudFiles.cpp ${PLACEREC_SRC}/io/PclCloudFiles.cpp ${PLACEREC_SRC}/io/PcdHeaderCheck.cpp
  ${PLACEREC_SRC}/io/PlyCloudFile.cpp
  ${PLACEREC_SRC}/io/KittiFiles.cpp ${PLACEREC_SRC}/io/AtomicFile.cpp ${PLACEREC_SRC}/core/LidarCloud.cpp)
target_link_libraries(fuzz_CloudFiles PRIVATE PkgConfig::PCL_IO)
placerec_fuzz_target(IniConfig ${PLACEREC_SRC}/config/AppConfig.cpp ${PLACEREC_SRC}/config/IniSyntax.cpp
  ${PLACEREC_SRC}/config/OptionsBase.cpp)
placerec_fuzz_target(RunFolder ${PLACEREC_SRC}/eval/RunFolder.cpp ${PLACEREC_SRC}/verify/ScanCheck.cpp)
find_package(OpenMP REQUIRED)
placerec_fuzz_target(ModelFiles ${PLACEREC_SRC}/bow/Vocabulary.cpp ${PLACEREC_SRC}/bow/NearestCentre.cpp
  ${PLACEREC_SRC}/fabmap/FabMapModel.cpp ${PLACEREC_SRC}/fabmap/ChowLiuTree.cpp ${PLACEREC_SRC}/fabmap/AppearanceVector.cpp
  ${PLACEREC_SRC}/io/ChecksummedFile.cpp ${PLACEREC_SRC}/io/AtomicFile.cpp)
target_link_libraries(fuzz_ModelFiles PRIVATE OpenMP::OpenMP_CXX)
find_package(mrpt-obs REQUIRED)
find_package(mrpt-maps REQUIRED)
find_package(mrpt-topography REQUIRED)
find_package(mrpt-vision REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs calib3d)
find_package(JPEG REQUIRED)
find_package(ZLIB REQUIRED)
placerec_fuzz_target(RawlogRecords LimitedMemory.cpp ${PLACEREC_SRC}/io/RawlogReader.cpp ${PLACEREC_SRC}/io/GzFileStream.cpp
  ${PLACEREC_SRC}/io/RawlogWriter.cpp
  ${PLACEREC_SRC}/io/RawlogBreak.cpp ${PLACEREC_SRC}/io/LidarAdaptor.cpp ${PLACEREC_SRC}/io/StereoAdaptor.cpp
  ${PLACEREC_SRC}/io/MotionAdaptor.cpp ${PLACEREC_SRC}/io/AtomicFile.cpp ${PLACEREC_SRC}/config/IniSyntax.cpp
  ${PLACEREC_SRC}/config/OptionsBase.cpp ${PLACEREC_SRC}/io/JpegErrors.cpp
  ${PLACEREC_SRC}/core/LidarCloud.cpp ${PLACEREC_SRC}/core/BeamTable.cpp ${PLACEREC_SRC}/core/Trajectory.cpp)
target_link_libraries(fuzz_RawlogRecords PRIVATE mrpt::obs mrpt::maps mrpt::topography mrpt::vision
  opencv_core opencv_imgproc opencv_imgcodecs opencv_calib3d JPEG::JPEG ZLIB::ZLIB ${CMAKE_DL_LIBS})
