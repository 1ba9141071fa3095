// The generated type support, with a deserialize() that cannot throw. fastddsgen 2.3's
// deserialize() catches only NotEnoughMemoryException; any other Fast CDR exception (a bad
// encapsulation byte, a bad enum or boolean) escapes into the DataReader's thread and terminates
// the process. One malformed sample from any peer would kill a sim (found by
// tests/fuzz/command_cdr_fuzz.cpp; the input is kept in tests/fuzz/regressions/command_cdr/).
// Here it is a sample that does not decode, which the reader drops.
#pragma once

#include <exception>

#include <fastdds/rtps/common/SerializedPayload.h>

namespace sightline::net {

template <class Generated>
class Hardened : public Generated {
 public:
  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t* payload, void* data) override {
    try {
      return Generated::deserialize(payload, data);
    } catch (const std::exception&) {  // eprosima::fastcdr::exception::Exception and std::bad_alloc
      return false;
    }
  }
};

}  // namespace sightline::net
