// Serialises a demo::msg::Reading with its generated type support and reads it back.
#include <cstdio>

#include "demo/msg/ReadingPubSubTypes.h"

int main() {
  demo::msg::Reading in;
  in.header().frame_id("camera");
  in.header().stamp().sec(7);
  in.value(2.5);
  demo::msg::ReadingPubSubType type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.m_typeSize);
  if (!type.serialize(&in, &payload)) return 1;
  demo::msg::Reading out;
  if (!type.deserialize(&payload, &out)) return 2;
  if (out.header().frame_id() != "camera" || out.header().stamp().sec() != 7 ||
      out.value() != 2.5) {
    return 3;
  }
  std::printf("roundtrip ok: %s %d %.1f\n", out.header().frame_id().c_str(),
              out.header().stamp().sec(), out.value());
  return 0;
}
