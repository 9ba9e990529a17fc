# twintag_common: the small base every module shares: 2D/3D poses, typed
# config parsing, CSV, atomic output, the dataset format and the camera model.
# It exists so mapping and tagdb can both read a dataset without depending on
# each other.
twintag_add_library(twintag_common
  SRCS
    src/errors.cc
    src/pose2.cc
    src/config.cc
    src/csv.cc
    src/atomic_output.cc
    src/camera_model.cc
    src/dataset.cc
    src/trajectory.cc
    src/progress.cc
    src/files.cc
    src/parallel.cc
    src/truth_kidnaps.cc
    src/image_times.cc
  PUBLIC_LINK Eigen3::Eigen
  PRIVATE_LINK yaml-cpp Threads::Threads)
