#pragma once
// The CDR layout of each message in messages.h, written once: Serialize(io, m)
// visits the fields in their ROS 2 order, and the same function decodes
// (CdrReader) and encodes (CdrWriter). Type names and definitions are in
// type_support.h.

#include <cstdint>
#include <vector>

#include "twintag/rosmsg/cdr.h"
#include "twintag/rosmsg/messages.h"

namespace twintag::rosmsg {

template <class Io>
void Serialize(Io& io, Time& m) {
  io("sec", m.sec);
  io("nanosec", m.nanosec);
}
template <class Io>
void Serialize(Io& io, Header& m) {
  io("stamp", m.stamp);
  io("frame_id", m.frame_id);
}
template <class Io>
void Serialize(Io& io, Vector3& m) {
  io("x", m.x);
  io("y", m.y);
  io("z", m.z);
}
template <class Io>
void Serialize(Io& io, Quaternion& m) {
  io("x", m.x);
  io("y", m.y);
  io("z", m.z);
  io("w", m.w);
}
template <class Io>
void Serialize(Io& io, Pose& m) {
  io("position", m.position);
  io("orientation", m.orientation);
}
template <class Io>
void Serialize(Io& io, PoseWithCovariance& m) {
  io("pose", m.pose);
  io("covariance", m.covariance);
}
template <class Io>
void Serialize(Io& io, Twist& m) {
  io("linear", m.linear);
  io("angular", m.angular);
}
template <class Io>
void Serialize(Io& io, TwistWithCovariance& m) {
  io("twist", m.twist);
  io("covariance", m.covariance);
}
template <class Io>
void Serialize(Io& io, Transform& m) {
  io("translation", m.translation);
  io("rotation", m.rotation);
}
template <class Io>
void Serialize(Io& io, TransformStamped& m) {
  io("header", m.header);
  io("child_frame_id", m.child_frame_id);
  io("transform", m.transform);
}
template <class Io>
void Serialize(Io& io, TFMessage& m) {
  io("transforms", m.transforms);
}
template <class Io>
void Serialize(Io& io, PoseStamped& m) {
  io("header", m.header);
  io("pose", m.pose);
}
template <class Io>
void Serialize(Io& io, PoseWithCovarianceStamped& m) {
  io("header", m.header);
  io("pose", m.pose);
}
template <class Io>
void Serialize(Io& io, Odometry& m) {
  io("header", m.header);
  io("child_frame_id", m.child_frame_id);
  io("pose", m.pose);
  io("twist", m.twist);
}
template <class Io>
void Serialize(Io& io, LaserScan& m) {
  io("header", m.header);
  io("angle_min", m.angle_min);
  io("angle_max", m.angle_max);
  io("angle_increment", m.angle_increment);
  io("time_increment", m.time_increment);
  io("scan_time", m.scan_time);
  io("range_min", m.range_min);
  io("range_max", m.range_max);
  io("ranges", m.ranges);
  io("intensities", m.intensities);
}
template <class Io>
void Serialize(Io& io, Image& m) {
  io("header", m.header);
  io("height", m.height);
  io("width", m.width);
  io("encoding", m.encoding);
  io("is_bigendian", m.is_bigendian);
  io("step", m.step);
  io("data", m.data);
}
template <class Io>
void Serialize(Io& io, CompressedImage& m) {
  io("header", m.header);
  io("format", m.format);
  io("data", m.data);
}
template <class Io>
void Serialize(Io& io, RegionOfInterest& m) {
  io("x_offset", m.x_offset);
  io("y_offset", m.y_offset);
  io("height", m.height);
  io("width", m.width);
  io("do_rectify", m.do_rectify);
}
template <class Io>
void Serialize(Io& io, CameraInfo& m) {
  io("header", m.header);
  io("height", m.height);
  io("width", m.width);
  io("distortion_model", m.distortion_model);
  io("d", m.d);
  io("k", m.k);
  io("r", m.r);
  io("p", m.p);
  io("binning_x", m.binning_x);
  io("binning_y", m.binning_y);
  io("roi", m.roi);
}
template <class Io>
void Serialize(Io& io, MapMetaData& m) {
  io("map_load_time", m.map_load_time);
  io("resolution", m.resolution);
  io("width", m.width);
  io("height", m.height);
  io("origin", m.origin);
}
template <class Io>
void Serialize(Io& io, OccupancyGrid& m) {
  io("header", m.header);
  io("info", m.info);
  io("data", m.data);
}

// A serialized message (with its encapsulation header) of type M. Throws
// CdrError naming the field that does not decode.
template <typename M>
M DecodeCdr(const uint8_t* data, size_t size) {
  CdrReader reader(data, size);
  M message;
  reader("", message);
  return message;
}
template <typename M>
M DecodeCdr(const std::vector<uint8_t>& bytes) {
  return DecodeCdr<M>(bytes.data(), bytes.size());
}

template <typename M>
std::vector<uint8_t> EncodeCdr(const M& message, Endian endian = Endian::kLittle) {
  CdrWriter writer(endian);
  writer("", message);
  return writer.Take();
}

}  // namespace twintag::rosmsg
