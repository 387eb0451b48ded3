semnav_test(eval/cli SOURCES app_test.cpp drive_command_test.cpp DEPS nav/core)
target_link_libraries(test_eval_cli PRIVATE nlohmann_json::nlohmann_json)
add_dependencies(test_eval_cli semnav)
