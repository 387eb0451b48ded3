semnav_test(nav/estimation
  SOURCES imu_preintegration_test.cpp manifolds_test.cpp factors_test.cpp
          marginalization_test.cpp triangulation_test.cpp smoother_options_test.cpp
          smoother_test.cpp map_landmark_factor_test.cpp
  DEPS nav/estimation nav/core)
