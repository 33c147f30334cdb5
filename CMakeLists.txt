cmake_minimum_required(VERSION 3.22)
# C as well as CXX: PCL's VTK config (later components) fails without C.
project(ris VERSION 0.1.0 LANGUAGES C CXX)

option(RIS_BUILD_TESTS "Build the GoogleTest suite" ON)
option(RIS_BUILD_BENCHMARKS "Build the Google Benchmark programs under bench/" ON)
option(RIS_BUILD_APP "Build the ris command-line program" ON)
option(RIS_WARNINGS_AS_ERRORS "Treat compiler warnings as errors" OFF)
# Optional components. Off, a component is neither built nor looked for by risConfig.cmake, and neither are its
# dependencies: RIS_WITH_CLOUD (PCL), RIS_WITH_SIM (MuJoCo, EGL, GLFW; execution, robot and experiments need it),
# RIS_WITH_SPEECH (PocketSphinx, espeak-ng, ALSA; dialogue, robot and experiments need it).
option(RIS_WITH_CLOUD "Build ris::cloud, the 3D pipeline on PCL" ON)
option(RIS_WITH_SIM "Build ris::sim (MuJoCo) and what stands on it: execution, robot, experiments" ON)
option(RIS_WITH_SPEECH "Build ris::speech and ris::dialogue (PocketSphinx, espeak-ng, ALSA)" ON)
# Sanitizer lanes (scripts/run test-asan, test-tsan, fuzz): every ris target is compiled with them, in a build
# folder of its own. "address" is AddressSanitizer with UndefinedBehaviorSanitizer, "thread" ThreadSanitizer.
set(RIS_SANITIZE "" CACHE STRING "Compile every ris target with sanitizers: empty, address or thread")
set_property(CACHE RIS_SANITIZE PROPERTY STRINGS "" address thread)
option(RIS_FUZZ "Build the libFuzzer targets under fuzz/ (clang only; implies RIS_SANITIZE=address)" OFF)
set(RIS_WITH_ROBOT OFF)
if(RIS_WITH_SIM AND RIS_WITH_SPEECH AND RIS_WITH_CLOUD)
  set(RIS_WITH_ROBOT ON)  # robot, experiments and the full command-line program
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

# Components are shared libraries: each program loads only what it uses. --as-needed keeps a library off a
# program's list when none of its symbols are used there (Debian's linker does not do that by default).
add_link_options(LINKER:--as-needed)
if(RIS_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "RIS_FUZZ needs clang (libFuzzer is part of it): configure a fresh build folder with "
                        "CC=clang CXX=clang++")
  endif()
  if(RIS_SANITIZE STREQUAL "")
    set(RIS_SANITIZE address)
  elseif(NOT RIS_SANITIZE STREQUAL "address")
    message(FATAL_ERROR "RIS_FUZZ runs under AddressSanitizer; RIS_SANITIZE is '${RIS_SANITIZE}'")
  endif()
  # Coverage for libFuzzer in every library; the fuzz targets add -fsanitize=fuzzer, which links its main.
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()
if(NOT RIS_SANITIZE STREQUAL "")
  # Line tables are enough for the sanitizers' stack traces, and far quicker to build and link than -g.
  add_compile_options($<IF:$<CXX_COMPILER_ID:Clang>,-gline-tables-only,-g1>)
endif()
if(RIS_SANITIZE STREQUAL "address")
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer -UNDEBUG)
  add_link_options(-fsanitize=address,undefined)
elseif(RIS_SANITIZE STREQUAL "thread")
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer -UNDEBUG)
  add_link_options(-fsanitize=thread)
elseif(NOT RIS_SANITIZE STREQUAL "")
  message(FATAL_ERROR "RIS_SANITIZE is '${RIS_SANITIZE}'; it is empty, address or thread")
endif()
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/${CMAKE_INSTALL_LIBDIR})
file(RELATIVE_PATH RIS_BIN_TO_LIB ${CMAKE_INSTALL_FULL_BINDIR} ${CMAKE_INSTALL_FULL_LIBDIR})
set(CMAKE_INSTALL_RPATH "$ORIGIN")

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nlohmann_json 3 REQUIRED)
find_package(fmt REQUIRED)
find_package(SQLite3 REQUIRED)
find_package(Threads REQUIRED)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs videoio)
find_package(Pagmo 2.18 REQUIRED)
if(RIS_WITH_CLOUD)
  find_package(PCL 1.13 REQUIRED COMPONENTS common filters sample_consensus segmentation search kdtree io surface features)
endif()
if(RIS_WITH_SIM)
  find_package(mujoco 2.2 REQUIRED)
  find_package(OpenGL REQUIRED COMPONENTS EGL)
  find_package(glfw3 3.3 REQUIRED)
endif()
if(RIS_WITH_SPEECH)
  find_package(PkgConfig REQUIRED)
  # PocketSphinx 0.8, espeak-ng and ALSA (the sound card) by pkg-config. Debian's sphinxbase.pc names
  # /usr/include/sphinxbase, which does not exist (its headers are under the multiarch path), so only existing
  # folders are used.
  pkg_check_modules(RIS_SPEECH REQUIRED pocketsphinx sphinxbase espeak-ng alsa)
  set(RIS_SPEECH_INCLUDES "")
  foreach(dir IN LISTS RIS_SPEECH_INCLUDE_DIRS)
    if(EXISTS "${dir}")
      list(APPEND RIS_SPEECH_INCLUDES "${dir}")
    endif()
  endforeach()
endif()

# Warnings live on one interface target that every ris target links privately.
add_library(ris_warnings INTERFACE)
target_compile_options(ris_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wno-unused-parameter
                       $<$<BOOL:${RIS_WARNINGS_AS_ERRORS}>:-Werror>)
# GCC 12 reports -Warray-bounds / -Wrestrict false positives inside libstdc++'s std::string (GCC bugs 105329,
# 105651); they say nothing about this code.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  target_compile_options(ris_warnings INTERFACE -Wno-array-bounds -Wno-restrict)
endif()

# ris_add_component(NAME SOURCES... [DEPS ...] [PRIVATE_DEPS ...] [PACKAGES ...])
# One shared library per component (ris_<name>, alias ris::<name>), public headers under include/ris/<name>/.
# PACKAGES names the packages its public headers need (keys of risConfig.cmake's package table); the ris
# components it needs are read from DEPS. Both go to risComponents.cmake, so that find_package(ris COMPONENTS x)
# looks only for what x needs.
set(RIS_COMPONENTS "")
set(RIS_COMPONENTS_FILE "")
function(ris_add_component name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS;PRIVATE_DEPS;PACKAGES" ${ARGN})
  add_library(ris_${name} SHARED ${ARG_SOURCES})
  add_library(ris::${name} ALIAS ris_${name})
  set_target_properties(ris_${name} PROPERTIES EXPORT_NAME ${name} OUTPUT_NAME ris_${name}
                                               VERSION ${PROJECT_VERSION}
                                               SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})
  target_include_directories(ris_${name} PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
                                                $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_link_libraries(ris_${name} PUBLIC ${ARG_DEPS} PRIVATE ris_warnings ${ARG_PRIVATE_DEPS})
  install(TARGETS ris_${name} EXPORT ris_${name}Targets
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(EXPORT ris_${name}Targets NAMESPACE ris:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/ris)
  set(requires "")
  foreach(dep IN LISTS ARG_DEPS)
    if(dep MATCHES "^ris::(.+)$")
      list(APPEND requires ${CMAKE_MATCH_1})
    endif()
  endforeach()
  set(links "")
  foreach(dep IN LISTS ARG_DEPS)
    if(NOT dep MATCHES "^ris::")
      list(APPEND links ${dep})
    endif()
  endforeach()
  set(RIS_COMPONENTS_FILE "${RIS_COMPONENTS_FILE}set(ris_${name}_REQUIRES \"${requires}\")\nset(ris_${name}_PACKAGES \"${ARG_PACKAGES}\")\nset(ris_${name}_PUBLIC_LINKS \"${links}\")\nset(ris_${name}_PRIVATE_LINKS \"${ARG_PRIVATE_DEPS}\")\n" PARENT_SCOPE)
  set(RIS_COMPONENTS ${RIS_COMPONENTS} ${name} PARENT_SCOPE)
endfunction()

# The data flow, from perception to grounding, inference and execution (docs/architecture.md draws it):
#   core → features → grounding → inference
#          features → vision → cloud
#   reconstruction (vision, inference, evolution);  sim (vision) → execution (sim, evolution)
#   speech, language → dialogue;  robot (dialogue, inference, reconstruction, sim);  experiments on top.
ris_add_component(core
  SOURCES src/core/error.cpp src/core/config.cpp src/core/text.cpp src/core/process.cpp
  DEPS Eigen3::Eigen nlohmann_json::nlohmann_json
  PACKAGES Eigen3 nlohmann_json)
ris_add_component(features
  SOURCES src/features/feature_schema.cpp src/features/relation_features.cpp
  DEPS ris::core Eigen3::Eigen nlohmann_json::nlohmann_json
  PRIVATE_DEPS fmt::fmt
  PACKAGES Eigen3 nlohmann_json)
ris_add_component(grounding
  SOURCES src/grounding/semantic_point_cloud.cpp src/grounding/store.cpp src/grounding/word_index.cpp src/grounding/csv.cpp
          src/grounding/exchange.cpp src/grounding/rivals.cpp
  DEPS ris::features
  PRIVATE_DEPS SQLite::SQLite3 fmt::fmt)
ris_add_component(inference
  SOURCES src/inference/word_model.cpp src/inference/model_cache.cpp src/inference/affine.cpp src/inference/clustering.cpp
          src/inference/prediction.cpp src/inference/basic_predictor.cpp src/inference/enhanced_predictor.cpp
          src/inference/contextual_gaussian_predictor.cpp src/inference/recognition.cpp
          src/inference/predictor_factory.cpp src/inference/scene_io.cpp src/inference/relation_model.cpp
  DEPS ris::grounding
  PRIVATE_DEPS fmt::fmt)
ris_add_component(vision
  SOURCES src/vision/camera.cpp src/vision/color.cpp src/vision/image_features.cpp src/vision/image_segmentation.cpp
          src/vision/overlay.cpp src/vision/frame_source.cpp
          src/vision/frame_recorder.cpp src/vision/box_sight.cpp
  DEPS ris::features opencv_core opencv_imgproc
  PRIVATE_DEPS opencv_imgcodecs opencv_videoio fmt::fmt
  PACKAGES OpenCV)
if(RIS_WITH_CLOUD)
  ris_add_component(cloud
    SOURCES src/cloud/features.cpp src/cloud/segmentation.cpp src/cloud/io.cpp src/cloud/synthetic_tabletop.cpp
            src/cloud/overlay.cpp
    DEPS ris::vision pcl_common pcl_search pcl_kdtree
    PRIVATE_DEPS pcl_filters pcl_sample_consensus pcl_segmentation pcl_io pcl_surface pcl_features opencv_imgproc
                 fmt::fmt
    PACKAGES PCL)
endif()
ris_add_component(evolution
  SOURCES src/evolution/steady_state_ga.cpp src/evolution/evolve.cpp
  DEPS ris::core Pagmo::pagmo
  PRIVATE_DEPS fmt::fmt
  PACKAGES Pagmo)
ris_add_component(reconstruction
  SOURCES src/reconstruction/shape_problem.cpp src/reconstruction/reconstruction.cpp src/reconstruction/imagine.cpp
  DEPS ris::vision ris::inference ris::evolution
  PRIVATE_DEPS fmt::fmt opencv_imgproc)
if(RIS_WITH_SIM)
  ris_add_component(sim
    SOURCES src/sim/mujoco.cpp src/sim/offscreen_camera.cpp src/sim/tabletop_scene.cpp src/sim/arm.cpp
            src/sim/trajectory.cpp src/sim/world.cpp src/sim/imperfections.cpp src/sim/hand_eye.cpp src/sim/viewer.cpp src/sim/watching.cpp
    DEPS ris::vision mujoco::mujoco
    PRIVATE_DEPS OpenGL::EGL glfw fmt::fmt opencv_imgproc
    PACKAGES mujoco)
  ris_add_component(execution
    SOURCES src/execution/feature_trajectory.cpp src/execution/generalization.cpp src/execution/dtw.cpp
            src/execution/action_library.cpp src/execution/execution.cpp src/execution/demonstrations.cpp
    DEPS ris::sim ris::evolution
    PRIVATE_DEPS fmt::fmt)
endif()
# The command language: the templates, the grammar the recognizer hears by and the parse of what was said.
ris_add_component(language
  SOURCES src/language/grammar.cpp src/language/command.cpp src/language/language.cpp
  DEPS ris::core
  PRIVATE_DEPS fmt::fmt)
if(RIS_WITH_SPEECH)
  ris_add_component(speech
    SOURCES src/speech/audio.cpp src/speech/synthesizer.cpp src/speech/grammar.cpp src/speech/recognizer.cpp
            src/speech/endpointer.cpp src/speech/audio_device.cpp src/speech/utterances.cpp
            src/speech/pronunciation.cpp src/speech/denoise.cpp src/speech/new_words.cpp src/speech/adaptation.cpp
    DEPS ris::core
    PRIVATE_DEPS ${RIS_SPEECH_LINK_LIBRARIES} fmt::fmt)
  target_include_directories(ris_speech PRIVATE ${RIS_SPEECH_INCLUDES})
  ris_add_component(dialogue
    SOURCES src/dialogue/state_machine.cpp src/dialogue/voice.cpp src/dialogue/plan.cpp
    DEPS ris::speech ris::language
    PRIVATE_DEPS fmt::fmt)
endif()
if(RIS_WITH_ROBOT)
  # The whole robot: the State Machine's Robot on the simulated world, from perception to the arm.
  ris_add_component(robot
    SOURCES src/robot/arm_drawing.cpp src/robot/sim_robot.cpp src/robot/acting.cpp src/robot/session.cpp
    DEPS ris::dialogue ris::inference ris::reconstruction ris::sim
    PRIVATE_DEPS fmt::fmt)
  ris_add_component(experiments
    SOURCES src/experiments/spatial.cpp src/experiments/report.cpp src/experiments/drawing.cpp
            src/experiments/robot_drawing.cpp src/experiments/spatial3d.cpp src/experiments/plot.cpp
            src/experiments/waxing.cpp src/experiments/report_files.cpp src/experiments/token_test.cpp
            src/experiments/touch_layouts.cpp
            src/experiments/actions.cpp src/experiments/examiner.cpp src/experiments/token_test_part6.cpp
            src/experiments/imagination_loop.cpp src/experiments/speech_eval.cpp src/experiments/new_words.cpp src/experiments/enrollment.cpp
    DEPS ris::inference ris::reconstruction ris::sim ris::execution ris::robot opencv_core
    PRIVATE_DEPS opencv_imgproc opencv_imgcodecs fmt::fmt)
endif()

file(WRITE ${PROJECT_BINARY_DIR}/risComponents.cmake
     "# Written by ris' CMakeLists.txt: the components of this build, what each needs.\nset(ris_AVAILABLE_COMPONENTS \"${RIS_COMPONENTS}\")\n${RIS_COMPONENTS_FILE}")
install(DIRECTORY include/ris DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
configure_package_config_file(cmake/risConfig.cmake.in ${PROJECT_BINARY_DIR}/risConfig.cmake
                              INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/ris)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/risConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/risConfig.cmake ${PROJECT_BINARY_DIR}/risConfigVersion.cmake
              ${PROJECT_BINARY_DIR}/risComponents.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/ris)

# The program, the tests and the benchmarks cover every component.
foreach(what IN ITEMS APP TESTS BENCHMARKS)
  if(RIS_BUILD_${what} AND NOT (RIS_WITH_ROBOT AND RIS_WITH_CLOUD))
    message(FATAL_ERROR "RIS_BUILD_${what} needs every component (RIS_WITH_CLOUD, RIS_WITH_SIM, RIS_WITH_SPEECH on); "
                        "set -DRIS_BUILD_${what}=OFF to build only the libraries")
  endif()
endforeach()

if(RIS_BUILD_APP)
  find_package(CLI11 REQUIRED)
  add_subdirectory(app)
endif()

if(RIS_BUILD_TESTS OR RIS_BUILD_BENCHMARKS)
  # The straightforward implementations the tests compare the fast code against and the benchmarks measure it
  # against (test/support/reference): linked by those only, never installed.
  add_library(ris_reference STATIC test/support/reference/image_segmentation.cpp
                                   test/support/reference/cloud_segmentation.cpp test/support/reference/dtw.cpp)
  target_include_directories(ris_reference PUBLIC ${PROJECT_SOURCE_DIR}/test/support PRIVATE ${PROJECT_SOURCE_DIR}/src)
  target_link_libraries(ris_reference PUBLIC ris::vision ris::cloud ris::execution
                        PRIVATE opencv_imgproc pcl_filters pcl_segmentation pcl_search pcl_kdtree ris_warnings)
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

if(RIS_FUZZ)
  enable_testing()
  add_subdirectory(fuzz)
endif()
