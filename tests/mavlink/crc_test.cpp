// CRC-16/MCRF4XX known answers and the CRC_EXTRA values the generated header carries.
#include <gtest/gtest.h>

#include "modules/mavlink/crc.h"
#include "modules/mavlink/messages.h"

namespace nnfc::mavlink {
namespace {

TEST(MavlinkCrc, Mcrf4xxCheckValue) {
  // The catalogued check value of CRC-16/MCRF4XX over "123456789".
  const uint8_t data[] = {'1', '2', '3', '4', '5', '6', '7', '8', '9'};
  EXPECT_EQ(crc_accumulate(data, sizeof data, kCrcInit), 0x6F91);
}

TEST(MavlinkCrc, EmptyInputIsTheInitialValue) { EXPECT_EQ(crc_accumulate(nullptr, 0, kCrcInit), kCrcInit); }

TEST(MavlinkMessages, CrcExtraMatchesPublishedValues) {
  // Published CRC_EXTRA values (MAVLink's common.xml as compiled by every generator).
  EXPECT_EQ(msg::Heartbeat::kCrcExtra, 50);
  EXPECT_EQ(msg::SysStatus::kCrcExtra, 124);
  EXPECT_EQ(msg::AttitudeQuaternion::kCrcExtra, 246);
  EXPECT_EQ(msg::CommandLong::kCrcExtra, 152);
  EXPECT_EQ(msg::Statustext::kCrcExtra, 83);
  EXPECT_EQ(msg::AvailableModes::kCrcExtra, 134);
  EXPECT_EQ(msg::CurrentMode::kCrcExtra, 193);
  EXPECT_EQ(msg::FileTransferProtocol::kCrcExtra, 84);
  EXPECT_EQ(msg::HilSensor::kCrcExtra, 108);
  EXPECT_EQ(msg::HilActuatorControls::kCrcExtra, 47);
  EXPECT_EQ(msg::HilStateQuaternion::kCrcExtra, 4);
  EXPECT_EQ(msg::AutopilotVersion::kCrcExtra, 178);
  EXPECT_EQ(msg::AvailableModesMonitor::kCrcExtra, 30);
  EXPECT_EQ(msg::MissionRequestList::kCrcExtra, 132);
  EXPECT_EQ(msg::MissionCount::kCrcExtra, 221);
  EXPECT_EQ(msg::SetupSigning::kCrcExtra, 71);
  EXPECT_EQ(msg::SetupSigning::kId, 256u);
  EXPECT_EQ(msg::SetupSigning::kMaxLength, 42);
  EXPECT_EQ(msg::ServoOutputRaw::kCrcExtra, 222);
  EXPECT_EQ(msg::VfrHud::kCrcExtra, 20);
  EXPECT_EQ(msg::BatteryStatus::kCrcExtra, 154);
  EXPECT_EQ(msg::BatteryStatus::kMinLength, 36);  // without the extensions
  // Not in node-mavlink's registry: computed by the generator from the spec's fields.
  EXPECT_EQ(msg::ProtocolVersion::kCrcExtra, 217);
  EXPECT_EQ(msg::ProtocolVersion::kId, 300u);
  EXPECT_EQ(msg::ProtocolVersion::kMaxLength, 22);
}

TEST(MavlinkMessages, TableIsSortedAndConsistent) {
  ASSERT_EQ(kMessageCount, 35u);
  for (size_t i = 0; i < kMessageCount; ++i) {
    EXPECT_LE(kMessages[i].min_length, kMessages[i].max_length) << kMessages[i].name;
    if (i > 0) {
      EXPECT_LT(kMessages[i - 1].id, kMessages[i].id);
    }
  }
  // Known layouts: extensions make the difference between the two lengths.
  EXPECT_EQ(msg::Heartbeat::kMinLength, 9);
  EXPECT_EQ(msg::Statustext::kMinLength, 51);
  EXPECT_EQ(msg::Statustext::kMaxLength, 54);
  EXPECT_EQ(msg::FileTransferProtocol::kMaxLength, 254);
  EXPECT_EQ(msg::Odometry::kId, 331u);  // HITL's external pose (issue 16)
  EXPECT_EQ(msg::Odometry::kMinLength, 230);
  EXPECT_EQ(msg::Odometry::kMaxLength, 233);
}

}  // namespace
}  // namespace nnfc::mavlink
