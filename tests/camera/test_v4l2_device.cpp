// The real seam on nodes that are not a camera: a clear error, never a hang.
#include <fcntl.h>
#include <linux/videodev2.h>
#include <sys/ioctl.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <cerrno>
#include <filesystem>

#include "sov/camera/factory.h"

namespace sov::camera {
namespace {

using namespace std::chrono_literals;

TEST(V4l2Device, MissingNodeIsKNotFoundNamingIt) {
  ASSERT_FALSE(std::filesystem::exists("/dev/video97"));
  auto cam = make_camera_source("v4l2:/dev/video97", CameraSettings{});
  ASSERT_TRUE(cam.ok()) << cam.error().message;
  const Status s = (*cam)->start();
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.error().code, ErrorCode::kNotFound);
  EXPECT_NE(s.error().message.find("/dev/video97"), std::string::npos) << s.error().message;
  const device::DeviceStatus st = (*cam)->status();
  EXPECT_EQ(st.state, device::DeviceState::kRecovering);
  EXPECT_EQ(st.backend, "v4l2:/dev/video97");
  EXPECT_EQ(st.counter("open_failures"), 1u);
  // next() keeps trying, within its timeout.
  auto pair = (*cam)->next(20ms);
  ASSERT_FALSE(pair.ok());
  EXPECT_EQ(pair.error().code, ErrorCode::kTimeout);
}

// Whether this process's ioctl() reaches the kernel with V4L2 requests: qemu-user (the aarch64
// tests) does not translate them and answers ENOSYS for any node.
bool v4l2_ioctls_reach_the_kernel() {
  const int fd = ::open("/dev/null", O_RDWR | O_CLOEXEC);
  if (fd < 0) return true;
  v4l2_capability cap{};
  const bool enosys = ::ioctl(fd, VIDIOC_QUERYCAP, &cap) != 0 && errno == ENOSYS;
  ::close(fd);
  return !enosys;
}

TEST(V4l2Device, ANodeThatIsNotV4l2SaysSo) {
  if (!v4l2_ioctls_reach_the_kernel())
    GTEST_SKIP() << "VIDIOC_QUERYCAP answers ENOSYS here (an emulator that does not translate V4L2 ioctls)";
  auto cam = make_camera_source("v4l2:/dev/null", CameraSettings{});
  ASSERT_TRUE(cam.ok());
  const Status s = (*cam)->start();
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.error().code, ErrorCode::kUnsupported);
  EXPECT_NE(s.error().message.find("not a V4L2 device"), std::string::npos) << s.error().message;
}

TEST(V4l2Device, EmptyDeviceIsInvalidInput) {
  auto cam = make_camera_source("v4l2:", CameraSettings{});
  ASSERT_FALSE(cam.ok());
  EXPECT_EQ(cam.error().code, ErrorCode::kInvalidInput);
}

}  // namespace
}  // namespace sov::camera
