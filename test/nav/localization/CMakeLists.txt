semnav_test(nav/localization
  SOURCES map_localizer_test.cpp map_matcher_test.cpp map_file_writer.cpp
  DEPS nav/localization nav/mapping)
target_link_libraries(test_nav_localization PRIVATE semnav_dep_geographiclib)

# `semnav nav --map` end to end (needs the executable).
semnav_test(nav/localization/cli SOURCES cli_test.cpp DEPS nav/core)
add_dependencies(test_nav_localization_cli semnav)
