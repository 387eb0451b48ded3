semnav_test(eval/experiments
  SOURCES slurm_test.cpp step_cache_test.cpp runner_test.cpp run_command_test.cpp sweep_slurm_test.cpp
  DEPS eval/experiments)
target_link_libraries(test_eval_experiments PRIVATE nlohmann_json::nlohmann_json)
# run_command_test.cpp runs the built semnav.
add_dependencies(test_eval_experiments semnav)
# The cluster tests (slurm_test, sweep_slurm_test) start daemons on loopback ports; never
# alongside the script test.
set_tests_properties(eval/experiments PROPERTIES RESOURCE_LOCK semnav_local_slurm)
