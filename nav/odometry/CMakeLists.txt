semnav_module(nav/odometry LAYER nav
  SOURCES odometry_options.cpp visual_inertial_odometry.cpp
  DEPS nav/core nav/tracking nav/semantic nav/estimation)
