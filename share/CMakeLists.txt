# Lays out build/share/placerec like an installed prefix's share/placerec:
# the default configuration; the sample drive the README's first command
# runs on (sample/urban: simulated at build time, lidar + stereo + odometry +
# GPS + ground truth); and sample/kitti00_4frames.rawlog, imported at build
# time from the real KITTI scans in tests/data.
set(PLACEREC_SHARE_OUT ${CMAKE_BINARY_DIR}/share/placerec)
set(SAMPLE_RAWLOG ${PLACEREC_SHARE_OUT}/sample/kitti00_4frames.rawlog)
set(KITTI_DIR ${PROJECT_SOURCE_DIR}/tests/data/kitti00)

add_custom_command(
  OUTPUT ${PLACEREC_SHARE_OUT}/config-ini/placerec.ini ${PLACEREC_SHARE_OUT}/config-ini/graphslam.ini
  COMMAND ${CMAKE_COMMAND} -E copy_if_different
          ${PROJECT_SOURCE_DIR}/config-ini/placerec.ini
          ${PLACEREC_SHARE_OUT}/config-ini/placerec.ini
  COMMAND ${CMAKE_COMMAND} -E copy_if_different
          ${PROJECT_SOURCE_DIR}/config-ini/graphslam.ini
          ${PLACEREC_SHARE_OUT}/config-ini/graphslam.ini
  DEPENDS ${PROJECT_SOURCE_DIR}/config-ini/placerec.ini ${PROJECT_SOURCE_DIR}/config-ini/graphslam.ini)

add_custom_command(
  OUTPUT ${SAMPLE_RAWLOG}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${PLACEREC_SHARE_OUT}/sample
  COMMAND $<TARGET_FILE:placerec-rawlog> import-kitti --sequence ${KITTI_DIR}
          --frames 94,95,198,199 --sensors lidar --out ${SAMPLE_RAWLOG}
  COMMAND ${CMAKE_COMMAND} -E copy ${KITTI_DIR}/README.md
          ${PLACEREC_SHARE_OUT}/sample/KITTI_NOTICE.md
  DEPENDS placerec-rawlog ${KITTI_DIR}/calib.txt ${KITTI_DIR}/times.txt
          ${KITTI_DIR}/poses/00.txt
  COMMENT "Importing the sample drive (KITTI 00, 4 frames)")

# The simulated sample: seed 1's urban network and a route of about 1.3 km
# planned over it (block loops, one driven again the other way, crossings),
# 0.78 frames a second, HDL-64E at 0.5 degrees, JPEG stereo pairs; under
# 30 MB (29.5: at 0.8 frames a second the town's outskirts took it over).
set(SIM_SAMPLE_DIR ${PLACEREC_SHARE_OUT}/sample/urban)
add_custom_command(
  OUTPUT ${SIM_SAMPLE_DIR}/drive.rawlog
  COMMAND ${CMAKE_COMMAND} -E rm -rf ${SIM_SAMPLE_DIR}
  COMMAND $<TARGET_FILE:placerec-rawlog> simulate --profile urban --seed 1
          --length 1360 --rate 0.78 --speed 10 --azimuth-resolution 0.5
          --image-format jpg --out ${SIM_SAMPLE_DIR}
  DEPENDS placerec-rawlog
  COMMENT "Simulating the sample drive (urban, about 155 frames)")

# The default model placerec-detect loads: both streams' vocabularies and
# FAB-MAP models, shipped in share/model/ (trained on two simulated drives
# of seeds no test drives, urban seed 2 and rural seed 3, by
# share/scripts/train-default-model.sh --ship). Shipped rather than trained
# here: k-means rounds by the nearest-centre kernel the CPU runs, so a
# model trained at build time would differ between machines, and with it
# every figure. The build checks each file against share/model/SHA256SUMS;
# the DefaultModel test trains it again and compares the bytes.
set(MODEL_SOURCE_DIR ${PROJECT_SOURCE_DIR}/share/model)
set(DEFAULT_MODEL ${PLACEREC_SHARE_OUT}/model/model.ini)
# The files are the ones SHA256SUMS lists (read again when it changes).
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${MODEL_SOURCE_DIR}/SHA256SUMS)
file(STRINGS ${MODEL_SOURCE_DIR}/SHA256SUMS MODEL_SUMS)
set(MODEL_SOURCES)
foreach(line IN LISTS MODEL_SUMS)
  string(REGEX REPLACE "^[0-9a-f]+  " "" name "${line}")
  list(APPEND MODEL_SOURCES ${MODEL_SOURCE_DIR}/${name})
endforeach()
add_custom_command(
  OUTPUT ${DEFAULT_MODEL}
  COMMAND ${CMAKE_COMMAND} -DMODEL_DIR=${MODEL_SOURCE_DIR} -DOUT_DIR=${PLACEREC_SHARE_OUT}/model
          -P ${PROJECT_SOURCE_DIR}/share/scripts/copy-checked-model.cmake
  DEPENDS ${MODEL_SOURCES} ${MODEL_SOURCE_DIR}/SHA256SUMS ${PROJECT_SOURCE_DIR}/share/scripts/copy-checked-model.cmake
  COMMENT "Checking and copying the default model (share/model)")

add_custom_target(placerec_share ALL DEPENDS
  ${PLACEREC_SHARE_OUT}/config-ini/placerec.ini ${PLACEREC_SHARE_OUT}/config-ini/graphslam.ini ${SAMPLE_RAWLOG}
  ${SIM_SAMPLE_DIR}/drive.rawlog ${DEFAULT_MODEL})

install(FILES ${PROJECT_SOURCE_DIR}/config-ini/placerec.ini ${PROJECT_SOURCE_DIR}/config-ini/graphslam.ini
  DESTINATION ${CMAKE_INSTALL_DATADIR}/placerec/config-ini)
install(DIRECTORY ${PLACEREC_SHARE_OUT}/sample ${PLACEREC_SHARE_OUT}/model
  DESTINATION ${CMAKE_INSTALL_DATADIR}/placerec)
