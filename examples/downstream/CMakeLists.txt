# A project that uses an installed ris: cmake -S examples/downstream -B build-example -DCMAKE_PREFIX_PATH=<prefix>
cmake_minimum_required(VERSION 3.22)
project(ris_downstream LANGUAGES C CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(ris 0.1 REQUIRED)
add_executable(01_imagine 01_imagine.cpp)
target_link_libraries(01_imagine PRIVATE ris::inference)
add_executable(02_see 02_see.cpp)
target_link_libraries(02_see PRIVATE ris::vision ris::inference)
