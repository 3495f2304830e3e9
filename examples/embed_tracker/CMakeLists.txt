# An AR application that embeds the ttool tracker, built against an installed ttool:
#   cmake -S examples/embed_tracker -B build-example -DCMAKE_PREFIX_PATH=/path/to/ttool/prefix
#   cmake --build build-example
cmake_minimum_required(VERSION 3.22)
project(embed_tracker LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(ttool 0.1 REQUIRED)

add_executable(embed_tracker main.cpp)
target_link_libraries(embed_tracker PRIVATE ttool::track)
