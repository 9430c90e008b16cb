#include "cli/progress.h"

#include <sstream>
#include <string>

#include <gtest/gtest.h>

namespace vidx {
namespace {

// The last bar drawn on `err` (after the last carriage return).
std::string LastBar(const std::ostringstream& err) {
  const std::string s = err.str();
  const size_t cr = s.rfind('\r');
  return cr == std::string::npos ? s : s.substr(cr);
}

TEST(IndexProgressTest, TwoPassVideoCountsTrackingAndRecognition) {
  std::ostringstream out, err;
  IndexProgress progress(out, err, /*bar=*/true, /*quiet=*/true);
  progress.OnBatchStart(1);
  progress.OnVideoStart("/v/a.avi", 100, 2);
  progress.OnFrames("/v/a.avi", 100, 1);
  progress.OnVideoStart("/v/a.avi", 100, 2);  // Redraw (forced) without changing counts.
  EXPECT_NE(LastBar(err).find("a.avi tracking"), std::string::npos) << LastBar(err);
  progress.OnFrames("/v/a.avi", 100, 1);
  progress.OnFrames("/v/a.avi", 50, 2);
  VideoOutcome done;
  done.path = "/v/b.avi";  // Another video finishing forces a redraw of a.avi's bar.
  done.kind = VideoOutcomeKind::kSkipped;
  progress.OnVideoDone(done);
  const std::string bar = LastBar(err);
  EXPECT_NE(bar.find(" 75%"), std::string::npos) << bar;
  EXPECT_NE(bar.find("150 frames"), std::string::npos) << bar;
  EXPECT_NE(bar.find("a.avi actions"), std::string::npos) << bar;
}

TEST(IndexProgressTest, OnePassVideoHasNoPhase) {
  std::ostringstream out, err;
  IndexProgress progress(out, err, /*bar=*/true, /*quiet=*/true);
  progress.OnBatchStart(1);
  progress.OnVideoStart("/v/a.avi", 200, 1);
  progress.OnFrames("/v/a.avi", 50, 1);
  progress.OnVideoStart("/v/a.avi", 200, 1);
  EXPECT_EQ(LastBar(err).find("tracking"), std::string::npos) << LastBar(err);
}

}  // namespace
}  // namespace vidx
