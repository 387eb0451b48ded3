semnav_module(sim/sensors LAYER sim
  SOURCES imu.cpp gps.cpp wheel_odometer.cpp euroc_format.cpp
  DEPS nav/core sim/trajectory
  EXTERNAL semnav_dep_geographiclib)
