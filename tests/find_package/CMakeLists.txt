# A consumer project of an installed fitconnect: proves install(EXPORT) and fitconnectConfig.cmake.
cmake_minimum_required(VERSION 3.25)
project(fitconnect_consumer LANGUAGES CXX)
find_package(fitconnect 0.1 REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE fitconnect::fitconnect)
