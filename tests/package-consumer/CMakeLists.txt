# A project outside the tree that uses the installed placerec package.
cmake_minimum_required(VERSION 3.22)
project(placerec_consumer CXX)
find_package(placerec 0.1 REQUIRED)
add_executable(consumer consumer.cpp)
target_link_libraries(consumer PRIVATE placerec::placerec)
