# ris_add_test(NAME SOURCES... DEPS...): one GoogleTest executable, registered with CTest per test case.
include(GoogleTest)
function(ris_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} GTest::gtest GTest::gtest_main ris_warnings)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)
endfunction()

# ris_add_component_test(COMPONENT DEPS...): test_<COMPONENT> from every <COMPONENT>/*_test.cpp, one test file per
# source file of the component that has behaviour to test.
function(ris_add_component_test component)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${component}/*_test.cpp)
  ris_add_test(test_${component} SOURCES ${sources} DEPS ris::${component} ${ARGN})
endfunction()

ris_add_component_test(core)
ris_add_component_test(features)
ris_add_component_test(grounding SQLite::SQLite3)
target_include_directories(test_grounding PRIVATE ${PROJECT_SOURCE_DIR}/src)  # word_index.h, internal to the store
ris_add_component_test(vision ris_reference opencv_imgcodecs opencv_videoio GTest::gmock)
ris_add_component_test(cloud ris_reference pcl_io opencv_imgcodecs GTest::gmock)
ris_add_component_test(sim ris::cloud GTest::gmock)
ris_add_component_test(evolution)
ris_add_component_test(reconstruction ris::inference)
ris_add_component_test(inference GTest::gmock)
ris_add_component_test(language)
ris_add_component_test(dialogue)
ris_add_component_test(robot)
ris_add_component_test(speech ris::grounding)
ris_add_component_test(execution ris_reference fmt::fmt)
ris_add_component_test(experiments opencv_imgcodecs GTest::gmock)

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
