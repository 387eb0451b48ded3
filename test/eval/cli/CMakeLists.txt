semnav_test(eval/cli SOURCES app_test.cpp drive_command_test.cpp DEPS nav/core)
add_dependencies(test_eval_cli semnav)
