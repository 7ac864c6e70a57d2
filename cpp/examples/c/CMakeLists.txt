# A standalone project that flies the Bennu hover through the installed tse3gnc C interface (tse3gnc::c):
# tse3gnc_c_example is pure C; tse3gnc_cpp_reference runs the C++ closed loop on the same inputs, and the
# ctest c_equals_cpp checks that both print the same figures (to round-off).
#   cmake -S cpp/examples/c -B build/c-example -DCMAKE_PREFIX_PATH=<install prefix> && cmake --build ...
cmake_minimum_required(VERSION 3.20)
project(tse3gnc_c_example C CXX)

find_package(tse3gnc CONFIG REQUIRED)

add_executable(tse3gnc_c_example main.c)
set_target_properties(tse3gnc_c_example PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
target_compile_options(tse3gnc_c_example PRIVATE -Wall -Wextra -pedantic -Werror)
target_link_libraries(tse3gnc_c_example PRIVATE tse3gnc::c m)

add_executable(tse3gnc_cpp_reference reference.cpp)
target_link_libraries(tse3gnc_cpp_reference PRIVATE tse3gnc::tse3gnc tse3gnc::c)

enable_testing()
add_test(NAME cpp_reference COMMAND tse3gnc_cpp_reference ${CMAKE_BINARY_DIR}/cpp_figures.txt)
set_tests_properties(cpp_reference PROPERTIES FIXTURES_SETUP figures)
add_test(NAME c_equals_cpp COMMAND tse3gnc_c_example ${CMAKE_BINARY_DIR}/cpp_figures.txt)
set_tests_properties(c_equals_cpp PROPERTIES FIXTURES_REQUIRED figures)
