# twintag_tagdb: the tag database format, tag families and geometry
# (later: detection and the Ceres survey; Ceres stays PRIVATE).
twintag_add_library(twintag_tagdb
  SRCS
    src/tag_family.cc
    src/tag_database.cc
    src/detector.cc
  PUBLIC_LINK twintag::common
  PRIVATE_LINK apriltag::apriltag apriltag::apriltag-utils)
