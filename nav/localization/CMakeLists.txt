semnav_module(nav/localization LAYER nav
  SOURCES localization_options.cpp map_source.cpp map_matcher.cpp map_localizer.cpp
  DEPS nav/core nav/tracking nav/semantic nav/estimation nav/odometry nav/mapping
  EXTERNAL semnav_dep_geographiclib)
