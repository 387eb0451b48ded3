# Geo-referenced map building, the mapping perspective of Murali et al. 2017 (s III-D):
# forward VIO pass with GPS -> global batch refinement (IMU + GPS + reprojection, Ceres
# SPARSE_SCHUR) -> landmark selection (nav/mapping/mapping_options.h). Every key is optional;
# absent keys take the code defaults. `semnav map --gate off|mode|bayes` sets gate.policy and
# odometry.gate.policy. GPS lever arm comes from the drive (mav0/gps0/sensor.yaml).
# Two gates: odometry.gate (the tracking class sets) picks the tracks the mapping drive's own
# forward pass and refinement use; gate (the mapping class sets) picks the refined landmarks
# the map keeps.
gate:                        # landmark selection: configs/gates/mapping.yaml, with configs/gates/mapping_bayes.yaml's matrix
  perspective: mapping
  policy: mode
  min_observations: 3
  valid_classes: [Pole, RoadMarking, Pavement, SignSymbol, Tree, Building, Fence]
  rejected_classes: [Sky, Pedestrian, Vehicle, Bike, Road]
  bayes:
    threshold: 0.5
    smoothing: 0.01
    confusion:
      Sky: {Sky: 0.9043, Building: 0.0479, Pole: 0.0048, Tree: 0.0335, SignSymbol: 0.0048, Fence: 0.0048}
      Building: {Sky: 0.0126, Building: 0.9372, Pole: 0.0063, Pavement: 0.0063, Tree: 0.0188, SignSymbol: 0.0063, Fence: 0.0063, Vehicle: 0.0063}
      Pole: {Sky: 0.0649, Building: 0.1731, Pole: 0.5672, Pavement: 0.0433, Tree: 0.1082, SignSymbol: 0.0433}
      RoadMarking: {RoadMarking: 0.0500, Road: 0.8075, Pavement: 0.1425}
      Road: {Building: 0.0021, RoadMarking: 0.0103, Road: 0.9588, Pavement: 0.0247, Vehicle: 0.0041}
      Pavement: {Building: 0.0618, RoadMarking: 0.0309, Road: 0.4327, Pavement: 0.3818, Fence: 0.0618, Pedestrian: 0.0309}
      Tree: {Sky: 0.0174, Building: 0.0313, Pole: 0.0070, Pavement: 0.0070, Tree: 0.9304, Fence: 0.0070}
      SignSymbol: {Sky: 0.0656, Building: 0.1750, Pole: 0.1313, Tree: 0.0656, SignSymbol: 0.5624}
      Fence: {Building: 0.1538, Pole: 0.0385, Pavement: 0.0769, Tree: 0.0962, Fence: 0.6154, Vehicle: 0.0192}
      Vehicle: {Building: 0.0362, Road: 0.0259, Pavement: 0.0155, Fence: 0.0103, Vehicle: 0.8966, Pedestrian: 0.0103, Bike: 0.0052}
      Pedestrian: {Building: 0.0037, Pole: 0.0022, Pavement: 0.0030, Vehicle: 0.0015, Pedestrian: 0.9852, Bike: 0.0044}
      Bike: {Building: 0.0275, Pavement: 0.0138, Fence: 0.0138, Vehicle: 0.0275, Pedestrian: 0.0551, Bike: 0.8623}
odometry:
  gate:                      # the mapping drive's tracks: configs/gates/tracking.yaml, the same matrix
    perspective: tracking
    policy: mode
    min_observations: 3
    valid_classes: [Building, Pole, RoadMarking, Road, Pavement, Tree, SignSymbol, Fence]
    rejected_classes: [Sky, Pedestrian, Vehicle, Bike]
    bayes:
      threshold: 0.5
      smoothing: 0.01
      confusion:
        Sky: {Sky: 0.9043, Building: 0.0479, Pole: 0.0048, Tree: 0.0335, SignSymbol: 0.0048, Fence: 0.0048}
        Building: {Sky: 0.0126, Building: 0.9372, Pole: 0.0063, Pavement: 0.0063, Tree: 0.0188, SignSymbol: 0.0063, Fence: 0.0063, Vehicle: 0.0063}
        Pole: {Sky: 0.0649, Building: 0.1731, Pole: 0.5672, Pavement: 0.0433, Tree: 0.1082, SignSymbol: 0.0433}
        RoadMarking: {RoadMarking: 0.0500, Road: 0.8075, Pavement: 0.1425}
        Road: {Building: 0.0021, RoadMarking: 0.0103, Road: 0.9588, Pavement: 0.0247, Vehicle: 0.0041}
        Pavement: {Building: 0.0618, RoadMarking: 0.0309, Road: 0.4327, Pavement: 0.3818, Fence: 0.0618, Pedestrian: 0.0309}
        Tree: {Sky: 0.0174, Building: 0.0313, Pole: 0.0070, Pavement: 0.0070, Tree: 0.9304, Fence: 0.0070}
        SignSymbol: {Sky: 0.0656, Building: 0.1750, Pole: 0.1313, Tree: 0.0656, SignSymbol: 0.5624}
        Fence: {Building: 0.1538, Pole: 0.0385, Pavement: 0.0769, Tree: 0.0962, Fence: 0.6154, Vehicle: 0.0192}
        Vehicle: {Building: 0.0362, Road: 0.0259, Pavement: 0.0155, Fence: 0.0103, Vehicle: 0.8966, Pedestrian: 0.0103, Bike: 0.0052}
        Pedestrian: {Building: 0.0037, Pole: 0.0022, Pavement: 0.0030, Vehicle: 0.0015, Pedestrian: 0.9852, Bike: 0.0044}
        Bike: {Building: 0.0275, Pavement: 0.0138, Fence: 0.0138, Vehicle: 0.0275, Pedestrian: 0.0551, Bike: 0.8623}
  estimation:                # configs/estimation/default.yaml (window smoother of the forward pass)
    window_size: 10
    max_iterations: 10
    num_threads: 1
    imu:                     # Kalibr units (MicroStrain 3DM-GX4-class MEMS)
      gyroscope_noise_density: 2.0e-4      # [rad/s/sqrt(Hz)]
      accelerometer_noise_density: 2.0e-3  # [m/s^2/sqrt(Hz)]
      gyroscope_random_walk: 2.0e-5        # [rad/s^2/sqrt(Hz)]
      accelerometer_random_walk: 2.0e-4    # [m/s^3/sqrt(Hz)]
      update_rate_hz: 100.0                # [Hz]
  observation_log_stride: 0  # no per-frame observation log (odometry evaluation only)
gps:
  enabled: true
  max_time_offset_s: 0.05    # keyframes between fixes: interpolate the two fixes within this [s]
  sigma_floor_m: 0.005       # added in quadrature to each fix's sigma [m]
refinement:
  enabled: true
  rounds: 2                  # solve, drop outlier observations, solve again
  max_iterations: 30         # per round
  num_threads: 1             # 1 is bit-reproducible
  pixel_sigma_px: 1.0
  reprojection_loss: huber
  reprojection_loss_scale: 2.0   # [sigmas]
  gps_loss: cauchy               # multipath
  gps_loss_scale: 3.0            # [sigmas]
  outlier_threshold_px: 4.0
  function_tolerance: 1.0e-7
selection:
  min_keyframes: 3
  max_mean_reprojection_error_px: 2.0
  min_triangulation_angle_deg: 3.0
  min_depth_m: 1.0
  max_depth_m: 80.0
descriptors:
  extract_at_keyframes: true # ORB re-extracted in each keyframe image, nearest within the radius
  match_radius_px: 2.0
