# A robot project embedding the installed engine through find_package.
cmake_minimum_required(VERSION 3.20)
project(xabsl_consumer LANGUAGES CXX)
find_package(xabsl_engine 0.1 REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE xabsl::engine)
