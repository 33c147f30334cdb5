cmake_minimum_required(VERSION 3.22)
# C as well as CXX: PCL's VTK config (later components) fails without C.
project(ris VERSION 0.1.0 LANGUAGES C CXX)

option(RIS_BUILD_TESTS "Build the GoogleTest suite" ON)
option(RIS_BUILD_BENCHMARKS "Build the Google Benchmark programs under bench/" ON)
option(RIS_BUILD_APP "Build the ris command-line program" ON)
option(RIS_WARNINGS_AS_ERRORS "Treat compiler warnings as errors" OFF)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs videoio)
find_package(PCL 1.13 REQUIRED COMPONENTS common filters sample_consensus segmentation search kdtree io surface features)
find_package(Pagmo 2.18 REQUIRED)
find_package(mujoco 2.2 REQUIRED)
find_package(OpenGL REQUIRED COMPONENTS EGL)
find_package(glfw3 3.3 REQUIRED)
find_package(PkgConfig REQUIRED)
# Speech: PocketSphinx 0.8, espeak-ng and ALSA (the sound card) by pkg-config. Debian's sphinxbase.pc names /usr/include/sphinxbase,
# which does not exist (its headers are under the multiarch path), so only existing folders are used.
pkg_check_modules(RIS_SPEECH REQUIRED pocketsphinx sphinxbase espeak-ng alsa)
set(RIS_SPEECH_INCLUDES "")
foreach(dir IN LISTS RIS_SPEECH_INCLUDE_DIRS)
  if(EXISTS "${dir}")
    list(APPEND RIS_SPEECH_INCLUDES "${dir}")
  endif()
endforeach()
find_package(SQLite3 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(fmt REQUIRED)
find_package(Threads REQUIRED)

# Warnings live on one interface target that every ris target links privately.
add_library(ris_warnings INTERFACE)
target_compile_options(ris_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wno-unused-parameter
                       $<$<BOOL:${RIS_WARNINGS_AS_ERRORS}>:-Werror>)
# GCC 12 reports -Warray-bounds / -Wrestrict false positives inside libstdc++'s std::string (GCC bugs 105329,
# 105651); they say nothing about this code.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  target_compile_options(ris_warnings INTERFACE -Wno-array-bounds -Wno-restrict)
endif()
install(TARGETS ris_warnings EXPORT risTargets)

# ris_add_component(NAME SOURCES... [DEPS ...] [PRIVATE_DEPS ...])
# One library per component (ris_<name>, alias ris::<name>), public headers under include/ris/<name>/.
function(ris_add_component name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS;PRIVATE_DEPS" ${ARGN})
  add_library(ris_${name} ${ARG_SOURCES})
  add_library(ris::${name} ALIAS ris_${name})
  set_target_properties(ris_${name} PROPERTIES EXPORT_NAME ${name} OUTPUT_NAME ris_${name})
  target_include_directories(ris_${name} PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
                                                $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_link_libraries(ris_${name} PUBLIC ${ARG_DEPS} PRIVATE ris_warnings ${ARG_PRIVATE_DEPS})
  install(TARGETS ris_${name} EXPORT risTargets
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
endfunction()

# Perception (vision) → grounding → inference; experiments sit on top.
ris_add_component(grounding
  SOURCES src/grounding/feature_schema.cpp src/grounding/semantic_point_cloud.cpp src/grounding/store.cpp
          src/grounding/exchange.cpp
  DEPS Eigen3::Eigen nlohmann_json::nlohmann_json
  PRIVATE_DEPS SQLite::SQLite3 fmt::fmt)
ris_add_component(vision
  SOURCES src/vision/camera.cpp src/vision/color.cpp src/vision/image_features.cpp src/vision/image_segmentation.cpp
          src/vision/image_segmentation_reference.cpp src/vision/overlay.cpp src/vision/frame_source.cpp
          src/vision/cloud_features.cpp src/vision/cloud_segmentation.cpp src/vision/cloud_io.cpp
          src/vision/synthetic_tabletop.cpp src/vision/cloud_overlay.cpp src/vision/frame_recorder.cpp
  DEPS ris::grounding opencv_core opencv_imgproc pcl_common pcl_filters pcl_sample_consensus pcl_segmentation
       pcl_search pcl_kdtree pcl_io pcl_surface pcl_features
  PRIVATE_DEPS opencv_imgcodecs opencv_videoio fmt::fmt)
ris_add_component(sim
  SOURCES src/sim/mujoco.cpp src/sim/offscreen_camera.cpp src/sim/tabletop_scene.cpp src/sim/arm.cpp
          src/sim/trajectory.cpp src/sim/world.cpp src/sim/viewer.cpp
  DEPS ris::vision mujoco::mujoco
  PRIVATE_DEPS OpenGL::EGL glfw fmt::fmt opencv_imgproc)
ris_add_component(reconstruction
  SOURCES src/reconstruction/steady_state_ga.cpp src/reconstruction/shape_problem.cpp
          src/reconstruction/reconstruction.cpp
  DEPS ris::vision Pagmo::pagmo
  PRIVATE_DEPS fmt::fmt opencv_imgproc)
ris_add_component(inference
  SOURCES src/inference/word_model.cpp src/inference/model_cache.cpp src/inference/affine.cpp src/inference/clustering.cpp
          src/inference/prediction.cpp src/inference/basic_predictor.cpp src/inference/enhanced_predictor.cpp
          src/inference/contextual_gaussian_predictor.cpp src/inference/recognition.cpp
          src/inference/predictor_factory.cpp
  DEPS ris::grounding
  PRIVATE_DEPS fmt::fmt)
ris_add_component(speech
  SOURCES src/speech/audio.cpp src/speech/synthesizer.cpp src/speech/grammar.cpp src/speech/recognizer.cpp
          src/speech/endpointer.cpp src/speech/audio_device.cpp
  PRIVATE_DEPS ${RIS_SPEECH_LINK_LIBRARIES} fmt::fmt)
target_include_directories(ris_speech PRIVATE ${RIS_SPEECH_INCLUDES})
ris_add_component(dialogue
  SOURCES src/dialogue/state_machine.cpp src/dialogue/voice.cpp
  DEPS ris::speech
  PRIVATE_DEPS fmt::fmt)
ris_add_component(execution
  SOURCES src/execution/feature_trajectory.cpp src/execution/generalization.cpp src/execution/dtw.cpp
          src/execution/action_library.cpp src/execution/execution.cpp src/execution/demonstrations.cpp
  DEPS ris::sim ris::reconstruction
  PRIVATE_DEPS fmt::fmt)
# The whole robot: the State Machine's Robot on the simulated world, from perception to the arm.
ris_add_component(robot
  SOURCES src/robot/arm_drawing.cpp src/robot/sim_robot.cpp
  DEPS ris::dialogue ris::inference ris::reconstruction ris::sim
  PRIVATE_DEPS fmt::fmt)
ris_add_component(experiments
  SOURCES src/experiments/spatial.cpp src/experiments/report.cpp src/experiments/drawing.cpp
          src/experiments/robot_drawing.cpp src/experiments/spatial3d.cpp src/experiments/plot.cpp
          src/experiments/waxing.cpp src/experiments/report_files.cpp src/experiments/token_test.cpp
  DEPS ris::inference ris::reconstruction ris::sim ris::execution ris::robot opencv_core
  PRIVATE_DEPS opencv_imgproc opencv_imgcodecs fmt::fmt)

install(DIRECTORY include/ris DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT risTargets NAMESPACE ris:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/ris)
configure_package_config_file(cmake/risConfig.cmake.in ${PROJECT_BINARY_DIR}/risConfig.cmake
                              INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/ris)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/risConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/risConfig.cmake ${PROJECT_BINARY_DIR}/risConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/ris)

if(RIS_BUILD_APP)
  find_package(CLI11 REQUIRED)
  add_subdirectory(app)
endif()

if(RIS_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(test)
endif()

if(RIS_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
