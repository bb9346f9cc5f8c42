#include <gtest/gtest.h>

#include "link_rig.h"
#include "sov/belt_output/link_status.h"

namespace sov::belt_output {
namespace {

TEST(LinkStatus, CountersInDeclarationOrder) {
  BeltLinkCounters c;
  c.scenes_submitted = 12;
  c.link_ups = 1;
  const std::string s = format_counters(c);
  EXPECT_EQ(s.rfind("scenes_submitted=12 scenes_sent=0 ", 0), 0u) << s;
  EXPECT_NE(s.find(" link_ups=1"), std::string::npos) << s;
}

TEST(LinkStatus, HealthTransportAndTheBeltsOwnReport) {
  testing::LinkRig r;
  BeltLink& link = *r.link;
  const Clock::time_point t0{std::chrono::seconds(5)};
  link.service(t0);
  EXPECT_EQ(format_link_status(link, t0).find("belt fw="), std::string::npos);
  r.from_belt(0x203, testing::spec_belt_status());
  link.service(t0 + std::chrono::milliseconds(10));
  const std::string s = format_link_status(link, t0 + std::chrono::milliseconds(10));
  EXPECT_EQ(s.rfind("belt link health=degraded (motor fault) transport=fake state=up\n", 0), 0u) << s;
  EXPECT_NE(s.find("belt fw=1.2.772 proto=1..1 actuators=16 layout=single first=-180.00 spacing=22.50 "
                   "faults=0x00000005 temperature=31.5C battery=3900mV 80% flags=0x02 rx_crc_errors=1 "
                   "rx_rejected=2\n"),
            std::string::npos)
      << s;
  belt::BeltStatus unknown;  // defaults: temperature, battery and charge unknown
  r.from_belt(0x204, unknown);
  link.service(t0 + std::chrono::milliseconds(20));
  const std::string u = format_link_status(link, t0 + std::chrono::milliseconds(20));
  EXPECT_NE(u.find(" temperature=unknown battery=unknown flags=0x00 "), std::string::npos) << u;
}

}  // namespace
}  // namespace sov::belt_output
