# Thin executables around app classes that tests drive directly.
add_library(placerec_detect_app STATIC detect/DetectApp.cpp)
target_include_directories(placerec_detect_app PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/detect)
target_link_libraries(placerec_detect_app PUBLIC placerec)
target_compile_options(placerec_detect_app PRIVATE -Wall -Wextra)

add_executable(placerec-detect detect/main.cpp)
target_link_libraries(placerec-detect PRIVATE placerec_detect_app)
install(TARGETS placerec-detect RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

add_library(placerec_train_app STATIC train/TrainApp.cpp)
target_include_directories(placerec_train_app PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/train)
target_link_libraries(placerec_train_app PUBLIC placerec)
target_compile_options(placerec_train_app PRIVATE -Wall -Wextra)

add_executable(placerec-train train/main.cpp)
target_link_libraries(placerec-train PRIVATE placerec_train_app)
install(TARGETS placerec-train RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
