// make_transport(): every spec form, and clear kInvalidInput errors for malformed ones.
#include <gtest/gtest.h>

#include "sov/belt_link/factory.h"

namespace sov::belt_link {
namespace {

TEST(TransportSpec, ParsesEveryForm) {
  auto s = parse_transport_spec("serial:/dev/ttyACM0");
  ASSERT_TRUE(s.ok());
  EXPECT_EQ(s->kind, TransportKind::kSerial);
  EXPECT_EQ(s->device, "/dev/ttyACM0");
  EXPECT_EQ(s->baud, 115200u);
  s = parse_transport_spec("serial:/dev/ttyUSB1@921600");
  ASSERT_TRUE(s.ok());
  EXPECT_EQ(s->device, "/dev/ttyUSB1");
  EXPECT_EQ(s->baud, 921600u);
  s = parse_transport_spec("can:can0");
  ASSERT_TRUE(s.ok());
  EXPECT_EQ(s->kind, TransportKind::kCan);
  EXPECT_EQ(s->device, "can0");
  EXPECT_FALSE(s->can_fd);
  s = parse_transport_spec("can:vcan1,fd");
  ASSERT_TRUE(s.ok());
  EXPECT_TRUE(s->can_fd);
  s = parse_transport_spec("usb:1d6b:0104");
  ASSERT_TRUE(s.ok());
  EXPECT_EQ(s->kind, TransportKind::kUsb);
  EXPECT_TRUE(s->usb_by_id);
  EXPECT_EQ(s->usb_vid, 0x1d6b);
  EXPECT_EQ(s->usb_pid, 0x0104);
  s = parse_transport_spec("usb");
  ASSERT_TRUE(s.ok());
  EXPECT_FALSE(s->usb_by_id);
  s = parse_transport_spec("fake");
  ASSERT_TRUE(s.ok());
  EXPECT_EQ(s->kind, TransportKind::kFake);
}

TEST(TransportSpec, MalformedSpecsAreInvalidInputNamingTheSpec) {
  for (const char* bad :
       {"", "tcp:1.2.3.4", "serial:", "serial:ttyACM0", "serial:/dev/ttyACM0@", "serial:/dev/x@0",
        "serial:/dev/x@fast", "can:", "can:can0,xl", "can:averyveryverylongname", "usb:1d6b",
        "usb:1d6b:", "usb:1d6b:10000", "usb:xyzw:0104", "usb:", "fake:1"}) {
    const auto s = parse_transport_spec(bad);
    ASSERT_FALSE(s.ok()) << bad;
    EXPECT_EQ(s.error().code, ErrorCode::kInvalidInput) << bad;
    EXPECT_NE(s.error().message.find(std::string("'") + bad + "'"), std::string::npos) << s.error().message;
  }
}

TEST(MakeTransport, BuildsTheFakeAndRejectsBadSpecs) {
  auto t = make_transport("fake");
  ASSERT_TRUE(t.ok());
  EXPECT_EQ((*t)->describe(), "fake");
  EXPECT_EQ((*t)->state(), LinkState::kClosed);
  auto bad = make_transport("serial");
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.error().code, ErrorCode::kInvalidInput);
}

}  // namespace
}  // namespace sov::belt_link

namespace sov::belt_link {
namespace {

TEST(MakeTransport, BuildsEveryBackendWithoutOpeningIt) {
  auto t = make_transport("serial:/dev/sov-no-such-tty@921600");
  ASSERT_TRUE(t.ok()) << t.error().message;
  EXPECT_EQ((*t)->describe(), "serial:/dev/sov-no-such-tty@921600");
  EXPECT_EQ((*t)->state(), LinkState::kClosed);
  auto can = make_transport("can:can7,fd");
  ASSERT_TRUE(can.ok()) << can.error().message;
  EXPECT_EQ((*can)->describe(), "can:can7,fd");
  auto usb = make_transport("usb:1D6B:0104");
  ASSERT_TRUE(usb.ok()) << usb.error().message;
  EXPECT_EQ((*usb)->describe(), "usb:1d6b:0104");
  auto any_usb = make_transport("usb");
  ASSERT_TRUE(any_usb.ok()) << any_usb.error().message;
  EXPECT_EQ((*any_usb)->describe(), "usb");
  auto odd = make_transport("serial:/dev/ttyACM0@12345");
  ASSERT_FALSE(odd.ok());
  EXPECT_EQ(odd.error().code, ErrorCode::kInvalidInput);
}

}  // namespace
}  // namespace sov::belt_link
