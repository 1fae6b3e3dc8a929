# Lays out build/share/placerec like an installed prefix's share/placerec:
# the default configuration, and the sample drive the README's first command
# runs on, imported at build time from the KITTI scans in tests/data.
set(PLACEREC_SHARE_OUT ${CMAKE_BINARY_DIR}/share/placerec)
set(SAMPLE_RAWLOG ${PLACEREC_SHARE_OUT}/sample/kitti00_4frames.rawlog)
set(KITTI_DIR ${PROJECT_SOURCE_DIR}/tests/data/kitti00)

add_custom_command(
  OUTPUT ${PLACEREC_SHARE_OUT}/config-ini/placerec.ini
  COMMAND ${CMAKE_COMMAND} -E copy_if_different
          ${PROJECT_SOURCE_DIR}/config-ini/placerec.ini
          ${PLACEREC_SHARE_OUT}/config-ini/placerec.ini
  DEPENDS ${PROJECT_SOURCE_DIR}/config-ini/placerec.ini)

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

add_custom_target(placerec_share ALL DEPENDS
  ${PLACEREC_SHARE_OUT}/config-ini/placerec.ini ${SAMPLE_RAWLOG})

install(FILES ${PROJECT_SOURCE_DIR}/config-ini/placerec.ini
  DESTINATION ${CMAKE_INSTALL_DATADIR}/placerec/config-ini)
install(DIRECTORY ${PLACEREC_SHARE_OUT}/sample
  DESTINATION ${CMAKE_INSTALL_DATADIR}/placerec)
