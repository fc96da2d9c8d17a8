#include "components/common/dds/topics.h"

#include <stdexcept>
#include <string>

namespace mqa::dds {

const TopicInfo* FindTopic(std::string_view name) {
  // Normalise "/x", "x" and "rt/x" to "rt/x" before comparing.
  if (name.starts_with('/')) name.remove_prefix(1);
  const bool has_prefix = name.starts_with("rt/");
  for (const TopicInfo& topic : kTopics) {
    std::string_view wire = topic.name;
    if (!has_prefix) wire.remove_prefix(3);
    if (wire == name) return &topic;
  }
  return nullptr;
}

QosProfile ProfileOfTopic(std::string_view name) {
  const TopicInfo* info = FindTopic(name);
  if (info == nullptr) {
    throw std::invalid_argument("dds: '" + std::string(name) +
                                "' is not in the topic table; pass a QoS profile");
  }
  return info->qos;
}

}  // namespace mqa::dds
