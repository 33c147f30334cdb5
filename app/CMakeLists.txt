add_executable(ris main.cpp knowledge_commands.cpp inference_commands.cpp experiment_commands.cpp vision_commands.cpp
                   vision_options.cpp reconstruction_commands.cpp sim_commands.cpp action_commands.cpp robot_commands.cpp common.cpp)
target_link_libraries(ris PRIVATE ris::experiments ris::robot ris::dialogue ris::speech ris::execution ris::sim ris::reconstruction ris::vision ris::inference ris::grounding opencv_imgcodecs CLI11::CLI11 fmt::fmt ris_warnings)
set_target_properties(ris PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
install(TARGETS ris RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
