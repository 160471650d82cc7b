// CDR decoding of every ROS 2 trajectory type and of tf2_msgs/msg/TFMessage
// (lib/log/cdr.h), on the raw message bytes.
#include <string_view>

#include "eva/common/error.h"
#include "log/cdr.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  for (const char* type :
       {"nav_msgs/Odometry", "geometry_msgs/PoseStamped", "geometry_msgs/PoseWithCovarianceStamped",
        "geometry_msgs/TransformStamped", eva::internal::kPx4Odometry}) {
    try {
      eva::internal::DecodeCdrPose(bytes, type, "fuzz");
    } catch (const eva::Error&) {
    }
  }
  try {
    eva::internal::DecodeCdrTfMessage(bytes, "fuzz");
  } catch (const eva::Error&) {
  }
  return 0;
}
