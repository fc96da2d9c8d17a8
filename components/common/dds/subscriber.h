#pragma once
// Typed RAII DataReader delivering each valid sample to a callback on the DDS
// listener thread. The callback must be quick; no exception escapes it (an
// exception is counted in errors() and the sample dropped, the reader lives on).

#include <atomic>
#include <chrono>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <functional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <thread>

#include "components/common/dds/participant.h"
#include "components/common/log/log.h"

namespace mqa::dds {

struct ReceiveInfo {
  int64_t source_timestamp_ns = 0;  // writer's clock at write()
  int64_t reception_timestamp_ns = 0;
};

template <class PubSubT>
class Subscriber {
 public:
  using Message = typename PubSubT::type;
  using Callback = std::function<void(const Message&, const ReceiveInfo&)>;

  Subscriber(Participant& participant, std::string_view topic_name, Callback callback)
      : Subscriber(participant, topic_name, ProfileOfTopic(topic_name), std::move(callback)) {}
  Subscriber(Participant& participant, std::string_view topic_name, QosProfile profile,
             Callback callback)
      : participant_(participant), listener_(std::move(callback)) {
    eprosima::fastdds::dds::Topic& topic = participant.FindOrCreateTopic(
        std::string(topic_name), eprosima::fastdds::dds::TypeSupport(new PubSubT()));
    listener_.topic_name = std::string(topic_name);
    reader_ = participant.subscriber().create_datareader(&topic, participant.CalcReaderQos(profile),
                                                         &listener_);
    if (reader_ == nullptr) {
      throw std::runtime_error("dds: cannot create reader on " + std::string(topic_name));
    }
  }
  ~Subscriber() {
    // Detach the listener first so no callback runs during deletion.
    reader_->set_listener(nullptr);
    participant_.subscriber().delete_datareader(reader_);
  }

  Subscriber(const Subscriber&) = delete;
  Subscriber& operator=(const Subscriber&) = delete;

  int matched_publishers() const { return listener_.matched.load(); }
  uint64_t received() const { return listener_.received.load(); }
  uint64_t errors() const { return listener_.errors.load(); }

  bool WaitForPublishers(int count, double timeout_s) const {
    return WaitUntil([&] { return listener_.matched.load() >= count; }, timeout_s);
  }

 private:
  struct Listener : eprosima::fastdds::dds::DataReaderListener {
    explicit Listener(Callback cb) : callback(std::move(cb)) {}

    void on_data_available(eprosima::fastdds::dds::DataReader* reader) override {
      eprosima::fastdds::dds::SampleInfo info;
      // Take everything queued; only valid samples carry data.
      while (reader->take_next_sample(&message, &info) == ReturnCode_t::RETCODE_OK) {
        if (!info.valid_data) continue;
        received.fetch_add(1);
        ReceiveInfo receive;
        receive.source_timestamp_ns = info.source_timestamp.to_ns();
        receive.reception_timestamp_ns = info.reception_timestamp.to_ns();
        try {
          callback(message, receive);
        } catch (const std::exception& e) {
          errors.fetch_add(1);
          Log().error("handler for {} failed: {}", topic_name, e.what());
        } catch (...) {
          errors.fetch_add(1);
          Log().error("handler for {} failed", topic_name);
        }
      }
    }
    void on_subscription_matched(
        eprosima::fastdds::dds::DataReader*,
        const eprosima::fastdds::dds::SubscriptionMatchedStatus& s) override {
      matched.store(s.current_count);
    }

    Callback callback;
    Message message;  // reused: no allocation per sample once sized
    std::string topic_name;
    std::atomic<int> matched{0};
    std::atomic<uint64_t> received{0};
    std::atomic<uint64_t> errors{0};
  };

  Participant& participant_;
  Listener listener_;
  eprosima::fastdds::dds::DataReader* reader_ = nullptr;
};

}  // namespace mqa::dds
