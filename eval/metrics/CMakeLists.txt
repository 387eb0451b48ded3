semnav_module(eval/metrics LAYER eval
  SOURCES trajectory_metrics.cpp resection.cpp
  DEPS nav/core nav/mapping nav/tracking
  EXTERNAL semnav_dep_opencv)
