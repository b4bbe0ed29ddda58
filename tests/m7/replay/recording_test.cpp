// The recorded SITL flight that the M7 replay test feeds its image (tests/m7/data/): a fresh recording
// must replay, through the flight firmware of the M7 image built for the host, into exactly the motor
// commands the SITL firmware published during that flight; and in the GCC release build (the one that
// made it) the committed file must equal the fresh recording byte for byte, so it cannot go stale.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>

#include "flight_replay.h"
#include "record_sitl_flight.h"
#include "sensor_sequence.h"

namespace {
namespace rp = nnfc::m7_replay;
namespace fl = nnfc::m7_flight;

const char* const kCommitted = NNFC_SOURCE_DIR "/tests/m7/data/sitl_x500_neural_square.nnfcseq";

const rp::Recording& fresh() {
  static const rp::Recording r = rp::record_sitl_flight(NNFC_SOURCE_DIR);
  return r;
}

std::vector<uint8_t> read_file(const char* path) {
  std::ifstream f(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>()};
}

TEST(M7Recording, FlightReachesTheNeuralModeAndFitsTheSizeBudget) {
  const auto& r = fresh();
  EXPECT_GT(r.neural_steps, 1300u);  // 2.1 s of the square at 650 Hz in the neural mode
  EXPECT_LT(r.bytes.size(), 110u * 1024u);
  rp::SequenceReader reader(r.bytes.data(), r.bytes.size());
  ASSERT_TRUE(reader.ok()) << reader.why();
  rp::Record rec;
  uint32_t n = 0;
  while (reader.next(&rec)) ++n;
  EXPECT_TRUE(reader.at_clean_end()) << (reader.why() ? reader.why() : "trailing bytes");
  EXPECT_EQ(n, r.motors.size());
}

TEST(M7Recording, CommittedFileIsACompleteSequence) {
  const std::vector<uint8_t> committed = read_file(kCommitted);
  rp::SequenceReader reader(committed.data(), committed.size());
  ASSERT_TRUE(reader.ok()) << kCommitted << ": " << reader.why();
  rp::Record rec;
  uint32_t n = 0, commands = 0;
  while (reader.next(&rec)) ++n, commands += (rec.flags & rp::kCommand) != 0;
  EXPECT_TRUE(reader.at_clean_end()) << kCommitted << ": " << (reader.why() ? reader.why() : "trailing bytes");
  EXPECT_GT(n, 2500u);
  EXPECT_EQ(commands, 5u);  // arm, take-off, neural mode, mission start, position mode
  // The parameters that differ from the defaults: configs/params/x500.yaml's and the mission's period.
  bool period = false;
  for (uint16_t i = 0; i < reader.num_params(); ++i) {
    char name[rp::kParamNameBytes + 1];
    float v = 0;
    reader.param(i, name, &v);
    period |= std::strcmp(name, "NN_TEST_TIME") == 0 && v == 0.7f;
  }
  EXPECT_TRUE(period) << "NN_TEST_TIME 0.7 not among the " << reader.num_params() << " recorded parameters";
}

TEST(M7Recording, TruncatedSequenceIsRejectedNotOverread) {
  const auto& r = fresh();
  for (size_t cut : {size_t(0), size_t(7), rp::kHeaderBytes - 1, r.bytes.size() / 2, r.bytes.size() - 1}) {
    std::vector<uint8_t> part(r.bytes.begin(), r.bytes.begin() + cut);  // exact size: ASan catches overreads
    rp::SequenceReader reader(part.data(), part.size());
    rp::Record rec;
    while (reader.next(&rec)) {
    }
    EXPECT_FALSE(reader.ok()) << cut;
    EXPECT_NE(reader.why(), nullptr);
  }
}

TEST(M7Recording, ReplayGivesTheSitlFlightsMotorCommands) {
  const auto& r = fresh();
  const char* why = nullptr;
  ASSERT_TRUE(fl::init(r.bytes.data(), r.bytes.size(), &why)) << why;
  ASSERT_EQ(fl::num_steps(), r.motors.size());
  uint32_t compared = 0, neural = 0;
  for (uint32_t i = 0; i < fl::num_steps(); ++i) {
    fl::StepResult s;
    ASSERT_TRUE(fl::step(&s, &why)) << i << ": " << why;
    ASSERT_EQ(s.motors_published, r.motors[i].published) << "record " << i;
    if (!s.motors_published) continue;
    ++compared;
    neural += int(s.nav_state) == fl::neural_mode_id();
    for (int k = 0; k < 4; ++k) {
      // The same code and compiler on the same inputs: bit for bit (NaN = motor off on both).
      const float a = s.motors[k], b = r.motors[i].motors[k];
      ASSERT_TRUE(std::memcmp(&a, &b, sizeof a) == 0) << "record " << i << " motor " << k << ": " << a << " vs " << b;
    }
  }
  EXPECT_GT(compared, 2500u);
  EXPECT_EQ(fl::neural_steps(), r.neural_steps);
  EXPECT_GT(neural, 1300u);
}

#if NNFC_RECORDING_BYTE_EXACT
TEST(M7Recording, CommittedFileEqualsAFreshRecording) {
  const std::vector<uint8_t> committed = read_file(kCommitted);
  const auto& r = fresh();
  size_t first = 0;
  while (first < committed.size() && first < r.bytes.size() && committed[first] == r.bytes[first]) ++first;
  EXPECT_TRUE(committed == r.bytes) << kCommitted << " (" << committed.size()
                                    << " bytes) differs from a fresh recording (" << r.bytes.size()
                                    << " bytes) from byte " << first
                                    << ": the flight changed (policy, parameters, modules, simulator); re-record "
                                    << "with build/release/tests/m7/m7_record_sitl_flight " << kCommitted;
}
#endif

}  // namespace
