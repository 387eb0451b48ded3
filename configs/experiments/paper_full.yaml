# The paper's study at the paper's scale (issue #21): paper.yaml's setup, tables and plots on
# the 5.6 km campus loop (configs/scenes/campus_loop.yaml, like the paper's campus loop, s IV-B),
# the town drive configs with the scene swapped and ~10-minute drives.
#   semnav run configs/experiments/paper_full.yaml -o out/paper_full --jobs 2
# 650 s per drive covers the whole loop (600 s drove 5.18 km of it); 13,000 frames a drive.
# The test drives write sun0 for the features table's shadow-edge split, not depth0 (0.8 MB a
# frame, 10 GB a drive at this length), so that table has no distance bands here.
# Its cost is in docs/performance.md ("The study at the paper's scale").
name: paper_full
drives:
  winter_morning: {config: ../drives/winter_morning.yaml,
                   set: [scene=../scenes/campus_loop.yaml, duration_s=650]}
  winter_noon: {config: ../drives/winter_noon.yaml,
                set: [scene=../scenes/campus_loop.yaml, duration_s=650, output.export_labels=true, output.sun_visibility=true]}
  spring_morning: {config: ../drives/spring_morning.yaml,
                   set: [scene=../scenes/campus_loop.yaml, duration_s=650, output.export_labels=true, output.sun_visibility=true]}
noise:
  segnet: {file: ../noise/segnet.yaml}
  segnet_lowrank: {file: ../noise/segnet_lowrank.yaml}
# No odometry_config / mapping_config / localization_config: every step uses its command's
# defaults, the paper's class sets (configs/experiments/ci.yaml keeps Road valid instead).
seeds: [1]
selection: {without: off, with: mode}
tables: [segmentation, resection, gps_denied, odometry, features]
mapping_drive: winter_morning
test_drives: [winter_noon, spring_morning]
navigation_noise: segnet
segmentation: {drives: [winter_noon, spring_morning], noise: [segnet, segnet_lowrank], stride: 20}
# The feature census of the test drives with the mapping drive's map (docs/features.md), about
# 650 frames per drive at this stride (a cost choice).
features: {stride: 20}
paper:
  # Table "accuracy comparison": SegNet and its low-rank approximation [%].
  - {table: segmentation, row: segnet, metric: global_accuracy, value: 90.0207}
  - {table: segmentation, row: segnet, metric: class_average_accuracy, value: 72.097}
  - {table: segmentation, row: segnet, metric: mean_iou, value: 60.15}
  - {table: segmentation, row: segnet_lowrank, metric: global_accuracy, value: 86.965}
  - {table: segmentation, row: segnet_lowrank, metric: class_average_accuracy, value: 74.292}
  - {table: segmentation, row: segnet_lowrank, metric: mean_iou, value: 56.03}
  # Table I: camera-resection error, mean / std [m], without / with semantic selection.
  - {table: resection, row: "winter partly cloudy morning (paper's own database drive)", metric: mean_m, without: 1.871, with: 1.457}
  - {table: resection, row: "winter partly cloudy morning (paper's own database drive)", metric: std_m, without: 5.745, with: 3.756}
  - {table: resection, row: winter_noon, metric: mean_m, without: 2.084, with: 1.586}
  - {table: resection, row: winter_noon, metric: std_m, without: 5.851, with: 3.141}
  - {table: resection, row: spring_morning, metric: mean_m, without: 1.405, with: 1.140}
  - {table: resection, row: spring_morning, metric: std_m, without: 0.992, with: 0.476}
  # Table II: GPS-denied navigation, 3D RMS / median / 90th percentile [m].
  - {table: gps_denied, row: winter_noon, metric: rms_m, without: 0.5378, with: 0.4207}
  - {table: gps_denied, row: winter_noon, metric: median_m, without: 0.3532, with: 0.2856}
  - {table: gps_denied, row: winter_noon, metric: p90_m, without: 0.7878, with: 0.6109}
  - {table: gps_denied, row: spring_morning, metric: rms_m, without: 1.1300, with: 0.9640}
  - {table: gps_denied, row: spring_morning, metric: median_m, without: 0.7077, with: 0.6227}
  - {table: gps_denied, row: spring_morning, metric: p90_m, without: 1.8656, with: 1.5476}
  # Table III: ORB-SLAM2 without / with the semantic selection on KITTI (no per-drive rows in
  # the paper): drift rate [%] and mean final location error [m].
  - {table: odometry, row: "KITTI open-loop (6 sequences)", metric: drift_pct, without: 1.6103, with: 1.5234}
  - {table: odometry, row: "KITTI open-loop (6 sequences)", metric: final_error_m, without: 24.6778, with: 23.3461}
  - {table: odometry, row: "KITTI closed-loop (5 sequences)", metric: drift_pct, without: 0.5369, with: 0.5292}
  - {table: odometry, row: "KITTI closed-loop (5 sequences)", metric: final_error_m, without: 13.7130, with: 13.5164}
  - {table: odometry, row: "KITTI overall (11 sequences)", metric: drift_pct, without: 0.9862, with: 0.9453}
  - {table: odometry, row: "KITTI overall (11 sequences)", metric: final_error_m, without: 19.6938, with: 18.878}
gates:
  # As in paper.yaml: the bound of issue #7; the direction is in the tables.
  gated_rms_m: {max: 1.0}
