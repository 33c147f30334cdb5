# ris_add_test(NAME SOURCES... DEPS...): one GoogleTest executable, registered with CTest per test case.
include(GoogleTest)
function(ris_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} GTest::gtest GTest::gtest_main ris_warnings)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)
endfunction()

ris_add_test(test_core
  SOURCES core/seed_test.cpp core/config_test.cpp
  DEPS ris::core)

ris_add_test(test_features
  SOURCES features/feature_schema_test.cpp
  DEPS ris::features)

ris_add_test(test_grounding
  SOURCES grounding/semantic_point_cloud_test.cpp grounding/store_test.cpp grounding/csv_test.cpp
          grounding/exchange_test.cpp
  DEPS ris::grounding SQLite::SQLite3)

ris_add_test(test_vision
  SOURCES vision/image_segmentation_test.cpp vision/image_features_test.cpp vision/color_test.cpp vision/real_images_test.cpp vision/frame_source_test.cpp
          vision/camera_test.cpp vision/overlay_test.cpp vision/frame_recorder_test.cpp
  DEPS ris::vision ris_reference opencv_imgcodecs opencv_videoio GTest::gmock)

ris_add_test(test_cloud
  SOURCES cloud/segmentation_test.cpp cloud/features_test.cpp cloud/io_test.cpp cloud/synthetic_tabletop_test.cpp
  DEPS ris::cloud ris_reference pcl_io opencv_imgcodecs GTest::gmock)

ris_add_test(test_sim
  SOURCES sim/tabletop_scene_test.cpp sim/arm_test.cpp sim/world_test.cpp sim/trajectory_test.cpp sim/viewer_test.cpp
  DEPS ris::sim ris::cloud)

ris_add_test(test_evolution
  SOURCES evolution/steady_state_ga_test.cpp evolution/evolve_test.cpp
  DEPS ris::evolution)

ris_add_test(test_reconstruction
  SOURCES reconstruction/reconstruction_test.cpp reconstruction/imagine_test.cpp reconstruction/shape_problem_test.cpp
  DEPS ris::reconstruction ris::inference)

ris_add_test(test_inference
  SOURCES inference/word_model_test.cpp inference/affine_test.cpp inference/clustering_test.cpp
          inference/basic_predictor_test.cpp inference/enhanced_predictor_test.cpp
          inference/contextual_gaussian_predictor_test.cpp inference/recognition_test.cpp
          inference/predictor_factory_test.cpp inference/scene_io_test.cpp
  DEPS ris::inference GTest::gmock)

ris_add_test(test_dialogue
  SOURCES dialogue/state_machine_test.cpp dialogue/voice_test.cpp
  DEPS ris::dialogue)
ris_add_test(test_robot
  SOURCES robot/sim_robot_test.cpp robot/arm_drawing_test.cpp robot/session_test.cpp
  DEPS ris::robot)
ris_add_test(test_speech
  SOURCES speech/audio_test.cpp speech/audio_device_test.cpp speech/endpointer_test.cpp speech/grammar_test.cpp
          speech/recognizer_test.cpp speech/synthesizer_test.cpp speech/utterances_test.cpp
  DEPS ris::speech ris::grounding)
ris_add_test(test_execution
  SOURCES execution/execution_test.cpp execution/action_library_test.cpp
          execution/demonstrations_test.cpp execution/dtw_test.cpp execution/generalization_test.cpp
  DEPS ris::execution ris_reference)
ris_add_test(test_experiments
  SOURCES experiments/spatial_test.cpp experiments/drawing_test.cpp experiments/robot_drawing_test.cpp
          experiments/spatial3d_test.cpp experiments/waxing_test.cpp experiments/token_test_test.cpp
  DEPS ris::experiments opencv_imgcodecs GTest::gmock)

if(RIS_BUILD_APP)
  ris_add_test(test_cli SOURCES app/cli_test.cpp app/vision_cli_test.cpp app/sim_cli_test.cpp
               app/robot_cli_test.cpp
               DEPS GTest::gmock ris::vision ris::cloud pcl_io opencv_imgcodecs opencv_videoio)
  target_compile_definitions(test_cli PRIVATE RIS_BINARY="$<TARGET_FILE:ris>" RIS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(test_cli ris)
endif()

# find_package(ris) from a downstream project, against an install of this build.
add_test(NAME install.downstream_find_package
         COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
                 -DWORK_DIR=${PROJECT_BINARY_DIR}/install_test -P ${CMAKE_CURRENT_SOURCE_DIR}/install_test.cmake)
set_tests_properties(install.downstream_find_package PROPERTIES LABELS install TIMEOUT 1200)

# The components' dependencies go along the data flow (cmake/architecture.cmake).
add_test(NAME architecture.layering
         COMMAND ${CMAKE_COMMAND} -DCOMPONENTS=${PROJECT_BINARY_DIR}/risComponents.cmake
                 -P ${PROJECT_SOURCE_DIR}/cmake/architecture.cmake)
set_tests_properties(architecture.layering PROPERTIES LABELS unit)
