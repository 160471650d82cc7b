// Decoding of every ROS 2 trajectory type, of geometry_msgs/TwistStamped and
// of tf2_msgs/msg/TFMessage (lib/log/cdr.h), on the raw message bytes, in
// CDR and in ROS1's serialization.
#include <string_view>

#include "cdr.h"
#include "eva/common/error.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using eva::internal::MessageEncoding;
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  for (const MessageEncoding encoding : {MessageEncoding::kCdr, MessageEncoding::kRos1}) {
    for (const char* type :
         {"nav_msgs/Odometry", "geometry_msgs/PoseStamped",
          "geometry_msgs/PoseWithCovarianceStamped", "geometry_msgs/TransformStamped",
          eva::internal::kPx4Odometry, eva::internal::kPointStamped}) {
      try {
        eva::internal::DecodeCdrPose(bytes, type, "fuzz", encoding);
      } catch (const eva::Error&) {
      }
    }
    try {
      eva::internal::DecodeCdrTwist(bytes, "fuzz", encoding);
    } catch (const eva::Error&) {
    }
    try {
      eva::internal::DecodeCdrTfMessage(bytes, "fuzz", encoding);
    } catch (const eva::Error&) {
    }
  }
  return 0;
}
