# A standalone project that embeds tse3gnc from an installed package (the flight-software use).
#   cmake -S cpp/examples -B build/example -DCMAKE_PREFIX_PATH=<install prefix> && cmake --build build/example
cmake_minimum_required(VERSION 3.20)
project(tse3gnc_example CXX)

find_package(tse3gnc CONFIG REQUIRED)

add_executable(tse3gnc_example main.cpp)
target_link_libraries(tse3gnc_example PRIVATE tse3gnc::tse3gnc)
