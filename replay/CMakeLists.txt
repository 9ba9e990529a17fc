# twintag_replay: the offline job `twintag localize` as stages (load ->
# replay with observers -> score -> write) and the only owner of the run
# folder it writes, which the report and the experiments read back.
twintag_add_library(twintag_replay
  SRCS
    src/run_folder.cc
    src/replay.cc
    src/run_recorder.cc
    src/localize_job.cc
  PUBLIC_LINK twintag::localization twintag::evaluation twintag::mapping twintag::tagdb twintag::common
  PRIVATE_LINK twintag::live nlohmann_json::nlohmann_json)
