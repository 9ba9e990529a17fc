# twintag_live: what a live robot node needs around the streaming localizer,
# without ROS: start-up policy, pose persistence, state and score, the tag
# detection thread and its hand-over. A ROS node is an adapter over it.
twintag_add_library(twintag_live
  SRCS
    src/pose_file.cc
    src/live_localizer.cc
    src/tag_worker.cc
    src/node_params.cc
    src/param_table.cc
    src/param_values.cc
    src/param_readers.cc
    src/param_docs.cc
  PUBLIC_LINK twintag::localization twintag::tagdb twintag::mapping twintag::common
  PRIVATE_LINK Threads::Threads)
