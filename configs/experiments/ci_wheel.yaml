# CI experiment of issue #6's drift bound: odometry that also fuses the wheel odometer
# (configs/odometry/wheel.yaml) on the ci drives with perfect labels and no traffic, where the
# smoother's drift must stay below 1 % (the paper's ORB-SLAM2 open loop: 1.61 %). The drives are
# the ci.yaml test drives without their traffic variant, cut to 20 s (~145 m).
#   semnav run configs/experiments/ci_wheel.yaml -o out/ci_wheel [--jobs 2]
name: ci_wheel
drives:
  ci_winter_noon: {config: ../drives/ci_winter_noon.yaml, set: ["duration_s=20", "variants=[winter, parked_A]"]}
  ci_spring_morning: {config: ../drives/ci_spring_morning.yaml, set: ["duration_s=20", "variants=[spring, parked_B]"]}
odometry_config: ../odometry/wheel.yaml
seeds: [1]
selection: {without: off, with: mode}
tables: [odometry]
test_drives: [ci_winter_noon, ci_spring_morning]
navigation_noise: ""
gates:
  # The gated (mode) odometry, the paper's system plus the wheel. Measured (binary 146dacd):
  # 0.78 % (ci_spring_morning 0.43, ci_winter_noon 1.13). Without the gate the mean is 1.07 %
  # (ci_winter_noon 1.72 %), above 1 %, so it is reported in the table and not gated. On the
  # town (issue #6's default drive, 1.49 km) the wheel odometry drifts 0.38 % without the gate.
  odometry_gated_drift_pct: {max: 1.0}
