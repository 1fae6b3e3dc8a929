# cmake -DMODEL_DIR=share/model -DOUT_DIR=build/share/placerec/model -P copy-checked-model.cmake
#
# The build's step for the default model: every file SHA256SUMS lists is
# checked against its checksum and copied to OUT_DIR. A file that differs,
# or is missing, stops the build naming it: a model that is not the one
# shipped would change every recognition figure the README reports.
file(STRINGS "${MODEL_DIR}/SHA256SUMS" lines)
if(NOT lines)
  message(FATAL_ERROR "${MODEL_DIR}/SHA256SUMS: missing or empty")
endif()
file(MAKE_DIRECTORY "${OUT_DIR}")
foreach(line IN LISTS lines)
  if(NOT line MATCHES "^([0-9a-f]+)  (.+)$")
    message(FATAL_ERROR "${MODEL_DIR}/SHA256SUMS: not a sha256sum line: ${line}")
  endif()
  set(expected "${CMAKE_MATCH_1}")
  set(name "${CMAKE_MATCH_2}")
  if(NOT EXISTS "${MODEL_DIR}/${name}")
    message(FATAL_ERROR "${MODEL_DIR}/${name}: missing (listed in SHA256SUMS)")
  endif()
  file(SHA256 "${MODEL_DIR}/${name}" actual)
  if(NOT actual STREQUAL expected)
    message(FATAL_ERROR "${MODEL_DIR}/${name}: SHA-256 ${actual}, SHA256SUMS says ${expected} "
      "(a damaged checkout, or a model trained again without shipping it: share/scripts/train-default-model.sh --ship)")
  endif()
  file(COPY "${MODEL_DIR}/${name}" DESTINATION "${OUT_DIR}")
endforeach()
