#pragma once
// Typed RAII DataWriter: Publisher<mqa::msg::QuestionPubSubType> writes Questions.

#include <atomic>
#include <chrono>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <stdexcept>
#include <string>
#include <string_view>
#include <thread>

#include "components/common/dds/participant.h"

namespace mqa::dds {

template <class PubSubT>
class Publisher {
 public:
  using Message = typename PubSubT::type;

  // The profile defaults to the topic table's (topics.h); an explicit profile is
  // for topics outside the table (tests, benchmarks).
  Publisher(Participant& participant, std::string_view topic_name)
      : Publisher(participant, topic_name, ProfileOfTopic(topic_name)) {}
  Publisher(Participant& participant, std::string_view topic_name, QosProfile profile)
      : participant_(participant) {
    eprosima::fastdds::dds::Topic& topic = participant.FindOrCreateTopic(
        std::string(topic_name), eprosima::fastdds::dds::TypeSupport(new PubSubT()));
    writer_ = participant.publisher().create_datawriter(&topic, participant.CalcWriterQos(profile),
                                                        &listener_);
    if (writer_ == nullptr) {
      throw std::runtime_error("dds: cannot create writer on " + std::string(topic_name));
    }
  }
  ~Publisher() { participant_.publisher().delete_datawriter(writer_); }

  Publisher(const Publisher&) = delete;
  Publisher& operator=(const Publisher&) = delete;

  // True when the sample was accepted by the writer. (write() returns bool in
  // Fast DDS 2.x; never assign it to a ReturnCode_t.)
  bool Publish(const Message& message) { return writer_->write(const_cast<Message*>(&message)); }

  int matched_subscribers() const { return listener_.matched.load(); }

  // Blocks until at least `count` readers matched, or `timeout_s` elapses.
  bool WaitForSubscribers(int count, double timeout_s) const {
    return WaitUntil([&] { return listener_.matched.load() >= count; }, timeout_s);
  }

  eprosima::fastdds::dds::DataWriter& writer() { return *writer_; }

 private:
  struct Listener : eprosima::fastdds::dds::DataWriterListener {
    void on_publication_matched(
        eprosima::fastdds::dds::DataWriter*,
        const eprosima::fastdds::dds::PublicationMatchedStatus& s) override {
      matched.store(s.current_count);
    }
    std::atomic<int> matched{0};
  };

  Participant& participant_;
  Listener listener_;
  eprosima::fastdds::dds::DataWriter* writer_ = nullptr;
};

}  // namespace mqa::dds
