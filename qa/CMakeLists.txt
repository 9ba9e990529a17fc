# twintag_qa: commissioning checks of a map and a tag database against each
# other and against a recording (validate), and where the tags can be seen
# from (coverage). OpenCV stays PRIVATE.
twintag_add_library(twintag_qa
  SRCS
    src/validation.cc
    src/coverage.cc
  PUBLIC_LINK twintag::mapping twintag::tagdb twintag::common
  PRIVATE_LINK nlohmann_json::nlohmann_json opencv_core opencv_imgproc opencv_imgcodecs)
target_include_directories(twintag_qa SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
