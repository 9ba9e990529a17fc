# twintag_report: charts (gnuplot), map pictures,
# the HTML report and the run video. OpenCV stays PRIVATE.
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs videoio)
twintag_add_library(twintag_report
  SRCS
    src/gnuplot.cc
    src/map_canvas.cc
    src/base64.cc
    src/gif_writer.cc
    src/run_report.cc
  PUBLIC_LINK twintag::replay twintag::localization twintag::mapping twintag::tagdb twintag::common
  PRIVATE_LINK nlohmann_json::nlohmann_json opencv_core opencv_imgproc opencv_imgcodecs opencv_videoio)
target_include_directories(twintag_report SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
