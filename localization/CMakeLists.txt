# twintag_localization: the runtime localizer. The only module that joins
# mapping (map files) and tagdb (tag database, detector); OpenCV stays PRIVATE.
twintag_add_library(twintag_localization
  SRCS
    src/likelihood_field.cc
    src/amcl_params.cc
    src/particle.cc
    src/motion_model.cc
    src/odometry_error_model.cc
    src/sensor_model.cc
    src/particle_filter.cc
    src/tag_fix.cc
    src/tag_measurement.cc
    src/localizer.cc
    src/localizer_setup.cc
    src/learnt_odometry.cc
    src/localizer_state.cc
    src/carried_estimate.cc
    src/init_mode.cc
    src/streaming_localizer.cc
    src/scan_refiner.cc
    src/closeness_surface.cc
  PUBLIC_LINK twintag::mapping twintag::tagdb twintag::common
  PRIVATE_LINK nlohmann_json::nlohmann_json opencv_core opencv_imgproc opencv_imgcodecs)
target_include_directories(twintag_localization SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
