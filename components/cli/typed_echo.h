#pragma once
// Subscribes to any topic of the topic table with its wire type, handing each
// sample's formatted text (and, for the scene graph, the message) to callbacks.

#include <functional>
#include <memory>
#include <string>

#include "components/common/dds/participant.h"
#include "components/common/dds/topics.h"

namespace mqa::cli {

class AnySubscription {
 public:
  virtual ~AnySubscription() = default;
  virtual int matched_publishers() const = 0;
};

using TextCallback = std::function<void(const std::string& text, int64_t source_timestamp_ns)>;

// Throws std::invalid_argument when the topic's type has no formatter.
std::unique_ptr<AnySubscription> SubscribeFormatted(dds::Participant& participant,
                                                    const dds::TopicInfo& topic,
                                                    TextCallback callback);

}  // namespace mqa::cli
