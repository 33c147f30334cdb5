# A project that uses an installed ris: cmake -S examples/downstream -B build-example -DCMAKE_PREFIX_PATH=<prefix>
# With -DRIS_DOWNSTREAM_LEAN=ON it asks only for ris::inference (and what it stands on), as a project on a
# machine without PCL, MuJoCo, EGL or the speech libraries would, and builds only 01_imagine.
cmake_minimum_required(VERSION 3.22)
project(ris_downstream LANGUAGES C CXX)
set(CMAKE_CXX_STANDARD 20)
option(RIS_DOWNSTREAM_LEAN "Use only ris::inference" OFF)
if(RIS_DOWNSTREAM_LEAN)
  find_package(ris 0.1 REQUIRED COMPONENTS inference)
else()
  find_package(ris 0.1 REQUIRED COMPONENTS inference vision cloud)
endif()
add_executable(01_imagine 01_imagine.cpp)
target_link_libraries(01_imagine PRIVATE ris::inference)
if(NOT RIS_DOWNSTREAM_LEAN)
  add_executable(02_see 02_see.cpp)
  target_link_libraries(02_see PRIVATE ris::vision ris::cloud ris::inference)
endif()
