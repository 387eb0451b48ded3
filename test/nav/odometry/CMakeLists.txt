semnav_test(nav/odometry
  SOURCES visual_inertial_odometry_test.cpp odometry_options_test.cpp
  DEPS nav/odometry)
