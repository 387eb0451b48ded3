# Odometry that also fuses the car's wheel odometer (mav0/wheel0 of a drive): its forward speed
# and the non-holonomic constraint at every keyframe (nav/estimation/wheel_speed_factor.h,
# docs/preintegration.md s6). Beyond the paper, whose system is IMU + camera: monocular VIO on
# a car at constant speed cannot observe scale against the forward accelerometer bias (Wu,
# Guo, Roumeliotis, "VINS on Wheels", ICRA 2017). Every other key: configs/odometry/default.yaml.
#   semnav nav DRIVE -o RUN --config configs/odometry/wheel.yaml
estimation:
  wheel_speed: {enabled: true}
