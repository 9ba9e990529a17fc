#include "node_params.h"

#include <XmlRpcValue.h>

#include <map>
#include <stdexcept>

#include "twintag/common/errors.h"
#include "twintag/live/param_readers.h"

namespace twintag::ros_node {
namespace {

// The master's value as the table's; a list or a struct is no parameter of ours.
live::ParamValue ToParamValue(XmlRpc::XmlRpcValue& v, const std::string& name) {
  switch (v.getType()) {
    case XmlRpc::XmlRpcValue::TypeBoolean:
      return static_cast<bool>(v);
    case XmlRpc::XmlRpcValue::TypeInt:
      return static_cast<int64_t>(static_cast<int>(v));
    case XmlRpc::XmlRpcValue::TypeDouble:
      return static_cast<double>(v);
    case XmlRpc::XmlRpcValue::TypeString:
      return static_cast<std::string>(v);
    default:
      throw std::runtime_error(name + ": expected a number, a bool or a string");
  }
}

}  // namespace

NodeConfig ReadNodeConfig(const ros::NodeHandle& private_nh) {
  std::vector<std::string> names;
  ros::NodeHandle(private_nh).getParamNames(names);
  const std::string prefix = private_nh.getNamespace() + "/";
  std::map<std::string, live::ParamValue> values;
  for (const std::string& full : names) {
    if (full.rfind(prefix, 0) != 0) continue;
    std::string key = full.substr(prefix.size());
    key = key.substr(0, key.find('/'));  // A struct's members belong to it.
    if (values.count(key)) continue;
    XmlRpc::XmlRpcValue v;
    if (!private_nh.getParam(key, v)) continue;
    // An ignored amcl key may hold anything; the table says which are.
    if (v.getType() == XmlRpc::XmlRpcValue::TypeStruct || v.getType() == XmlRpc::XmlRpcValue::TypeArray) {
      values[key] = std::string();
      continue;
    }
    values[key] = ToParamValue(v, prefix + key);
  }
  NodeConfig c;
  try {
    c.ignored = live::ApplyRos1Params(values, prefix, &c).ignored;
  } catch (const InputError& e) {
    throw std::runtime_error(e.what());
  }
  if (const std::string why = c.Check(); !why.empty()) throw std::runtime_error(prefix + ": " + why);
  return c;
}

}  // namespace twintag::ros_node
