#include "eval/segment_pairing.h"

#include <gtest/gtest.h>

namespace vidx {
namespace {

// A track whose box is `box` in frames [first, last] (0-based).
Track Walker(int64_t local_id, int64_t first, int64_t last, const BoxPx& box) {
  Track t;
  t.local_id = local_id;
  for (int64_t f = first; f <= last; ++f) {
    TrackPoint p;
    p.frame_index = f;
    p.box = box;
    t.points.push_back(p);
  }
  return t;
}

void AddPerson(int64_t id, int64_t first, int64_t last, const BoxPx& box, std::vector<MotBox>* gt) {
  for (int64_t f = first; f <= last; ++f) gt->push_back({f + 1, id, box, 1});  // MOT frames are 1-based.
}

const BoxPx kLeft{10, 10, 20, 50};
const BoxPx kRight{200, 10, 20, 50};

TEST(SegmentPairingTest, NamesRoundTrip) {
  for (SegmentPairing p : {SegmentPairing::kSegment, SegmentPairing::kTrack}) {
    auto parsed = ParseSegmentPairing(SegmentPairingName(p));
    ASSERT_TRUE(parsed.ok());
    EXPECT_EQ(*parsed, p);
  }
  EXPECT_FALSE(ParseSegmentPairing("frame").ok());
}

// Track 1 follows person 7 for frames 0..59, then (an identity switch) person
// 8 for frames 60..79; track 2 overlaps no one.
class SwitchTest : public ::testing::Test {
 protected:
  void SetUp() override {
    Track t = Walker(1, 0, 59, kLeft);
    const Track after = Walker(1, 60, 79, kRight);
    t.points.insert(t.points.end(), after.points.begin(), after.points.end());
    tracks_ = {t, Walker(2, 0, 30, BoxPx{400, 300, 20, 50})};
    AddPerson(7, 0, 79, kLeft, &gt_);
    AddPerson(8, 0, 79, kRight, &gt_);
  }
  std::vector<Track> tracks_;
  std::vector<MotBox> gt_;
};

TEST_F(SwitchTest, SegmentPairingFollowsTheBoxesUnderTheSegment) {
  const TrackPersonPairing pairing(tracks_, gt_, SegmentPairing::kSegment);
  EXPECT_EQ(pairing.NumPairedTracks(), 1u);
  EXPECT_EQ(pairing.PersonOf(1, 0, 40), 7);
  EXPECT_EQ(pairing.PersonOf(1, 62, 79), 8);
  EXPECT_EQ(pairing.PersonOf(1, 50, 79), 8);  // 20 frames of 8 against 10 of 7.
  // No overlap in the segment's frames: the whole track's person.
  EXPECT_EQ(pairing.PersonOf(1, 100, 120), 7);
  EXPECT_EQ(pairing.PersonOf(2, 0, 30), -2);
  EXPECT_EQ(pairing.PersonOf(9, 0, 30), -9);
}

TEST_F(SwitchTest, TrackPairingChargesTheWholeTracksPerson) {
  const TrackPersonPairing pairing(tracks_, gt_, SegmentPairing::kTrack);
  EXPECT_EQ(pairing.PersonOf(1, 0, 40), 7);
  EXPECT_EQ(pairing.PersonOf(1, 62, 79), 7);
  EXPECT_EQ(pairing.PersonOf(2, 0, 30), -2);
}

TEST(SegmentPairingTest, OverlapBelowTheThresholdDoesNotPair) {
  std::vector<MotBox> gt;
  AddPerson(3, 0, 9, BoxPx{10, 10, 20, 50}, &gt);
  // Shifted by half its width: IoU = 10*50 / (2*20*50 - 10*50) = 1/3.
  const TrackPersonPairing pairing({Walker(1, 0, 9, BoxPx{20, 10, 20, 50})}, gt, SegmentPairing::kSegment);
  EXPECT_EQ(pairing.NumPairedTracks(), 0u);
  EXPECT_EQ(pairing.PersonOf(1, 0, 9), -1);
  const TrackPersonPairing loose({Walker(1, 0, 9, BoxPx{20, 10, 20, 50})}, gt, SegmentPairing::kSegment, 0.3);
  EXPECT_EQ(loose.PersonOf(1, 0, 9), 3);
}

}  // namespace
}  // namespace vidx
