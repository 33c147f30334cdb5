# The ris program: `ris` with the built-in commands on the knowledge store and prediction, and one module per
# group of the other commands, loaded when asked for (modules.h). Modules go to <libdir>/ris.
set(RIS_MODULE_DIR ${CMAKE_INSTALL_LIBDIR}/ris)
file(RELATIVE_PATH RIS_BIN_TO_MODULES ${CMAKE_INSTALL_FULL_BINDIR} ${CMAKE_INSTALL_FULL_LIBDIR}/ris)

# Helpers every command uses (the store option, predictor options, JSON files, seeds).
add_library(ris_cli_common STATIC common.cpp)
target_link_libraries(ris_cli_common PUBLIC ris::inference CLI11::CLI11 PRIVATE fmt::fmt ris_warnings)

add_executable(ris main.cpp modules.cpp knowledge_commands.cpp inference_commands.cpp)
target_compile_definitions(ris PRIVATE RIS_BIN_TO_MODULES="${RIS_BIN_TO_MODULES}")
target_link_libraries(ris PRIVATE ris_cli_common ris::grounding ris::inference ${CMAKE_DL_LIBS} fmt::fmt ris_warnings)
set_target_properties(ris PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin
                                     INSTALL_RPATH "$ORIGIN/${RIS_BIN_TO_LIB}")
install(TARGETS ris RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# ris_add_module(NAME SOURCES... DEPS...): the module ris_cli_<NAME>.so.
function(ris_add_module name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
add_library(ris_cli_${name} MODULE ${ARG_SOURCES})
  set_target_properties(ris_cli_${name} PROPERTIES PREFIX "" OUTPUT_NAME ris_cli_${name}
                        LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/${RIS_MODULE_DIR} INSTALL_RPATH "$ORIGIN/..")
target_link_libraries(ris_cli_${name} PRIVATE ris_cli_common ${ARG_DEPS} fmt::fmt ris_warnings)
  install(TARGETS ris_cli_${name} LIBRARY DESTINATION ${RIS_MODULE_DIR})
  add_dependencies(ris ris_cli_${name})
endfunction()

# What the vision-using commands share (segmentation options, image canvases).
add_library(ris_cli_vision STATIC vision_options.cpp)
target_link_libraries(ris_cli_vision PUBLIC ris_cli_common ris::vision ris::inference PRIVATE fmt::fmt ris_warnings)

ris_add_module(perception SOURCES perception_commands.cpp vision_commands.cpp
               DEPS ris_cli_vision ris::cloud ris::grounding opencv_imgcodecs)
ris_add_module(imagine SOURCES reconstruction_commands.cpp mujoco_warnings.cpp DEPS ris_cli_vision ris::experiments)
ris_add_module(sim SOURCES sim_commands.cpp mujoco_warnings.cpp DEPS ris_cli_vision ris::robot ris::cloud ris::experiments)
ris_add_module(action SOURCES action_commands.cpp mujoco_warnings.cpp DEPS ris::experiments ris::execution)
ris_add_module(experiment SOURCES experiment_commands.cpp mujoco_warnings.cpp DEPS ris::experiments)
ris_add_module(robot SOURCES robot_commands.cpp mujoco_warnings.cpp DEPS ris::experiments ris::robot)
