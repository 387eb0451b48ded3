semnav_module(nav/mapping LAYER nav
  SOURCES map_writer.cpp map_reader.cpp internal/sqlite_util.cpp internal/schema_sql.cpp
          mapping_options.cpp map_builder.cpp
  DEPS nav/core nav/semantic nav/tracking nav/estimation nav/odometry
  EXTERNAL SQLite::SQLite3 semnav_dep_geographiclib Ceres::ceres)
