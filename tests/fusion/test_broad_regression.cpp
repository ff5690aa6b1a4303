// Regression on the BROAD trials in ../shared/data/imu/broad (read at runtime, never copied).
// Metric as BROAD defines it: q_err = q_est * q_gt^-1, total = 2 acos|w|, RMSE over the
// movement samples with valid truth; 6D removes one constant heading offset per trial
// (circular mean of the signed heading error). Thresholds sit slightly above what the
// filter reaches today (docs/fusion.md), so a regression fails and an improvement does not.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "proprio/fusion/broad_csv.hpp"
#include "proprio/fusion/imu_filter.hpp"
#include "proprio/fusion/madgwick.hpp"

namespace proprio::fusion {
namespace {

struct TrialLimit {
  const char* prefix;
  double max_9d_deg;
  double max_6d_deg;
};

// Reached (9D / 6D): see docs/fusion.md; limits are those plus about 0.1 deg.
constexpr TrialLimit kLimits[] = {
    {"05_", 0.97, 0.92}, {"07_", 1.69, 1.60}, {"10_", 0.96, 1.37},
    {"15_", 1.88, 1.06}, {"21_", 1.54, 4.73}, {"24_", 1.64, 1.14},
    {"26_", 1.61, 1.12}, {"30_", 1.81, 3.35}, {"34_", 1.51, 3.30},
};
// Reached 1.41 / 1.96; the targets are 2.0 / 2.0.
constexpr double kMaxMean9d = 1.46;
constexpr double kMaxMean6d = 2.00;

std::string broad_dir() { return std::string(PROPRIO_SHARED_DIR) + "/data/imu/broad"; }

double total_rmse_deg(const std::vector<glm::quat>& est, const BroadTrial& trial, bool six_d) {
  std::vector<glm::dquat> err;
  double s = 0.0;
  double c = 0.0;
  for (std::size_t i = 0; i < est.size(); ++i) {
    if (!trial.evaluated[i]) continue;
    // A NaN estimate would come out as 0 deg through fmin below: count it as infinitely wrong.
    if (!std::isfinite(est[i].w) || !std::isfinite(est[i].x) || !std::isfinite(est[i].y) || !std::isfinite(est[i].z)) {
      return INFINITY;
    }
    const glm::quat& g = trial.truth[i];
    const glm::dquat e = glm::normalize(glm::dquat(est[i].w, est[i].x, est[i].y, est[i].z) *
                                        glm::conjugate(glm::normalize(glm::dquat(g.w, g.x, g.y, g.z))));
    err.push_back(e);
    const double signed_heading = 2.0 * std::atan2(e.z * (e.w < 0.0 ? -1.0 : 1.0), std::fabs(e.w));
    s += std::sin(signed_heading);
    c += std::cos(signed_heading);
  }
  if (err.empty()) return NAN;
  const double offset = six_d ? std::atan2(s, c) : 0.0;
  const glm::dquat rz(std::cos(-offset / 2.0), 0.0, 0.0, std::sin(-offset / 2.0));
  double sum = 0.0;
  for (const glm::dquat& e0 : err) {
    const glm::dquat e = six_d ? rz * e0 : e0;
    const double a = 2.0 * std::acos(std::fmin(1.0, std::fabs(e.w)));
    sum += a * a;
  }
  return std::sqrt(sum / static_cast<double>(err.size())) * 180.0 / M_PI;
}

class BroadRegression : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!std::filesystem::is_directory(broad_dir())) {
      GTEST_SKIP() << "\n*** BROAD data not found at " << broad_dir()
                   << " -- the fusion accuracy regression was NOT run ***";
    }
  }
};

TEST_F(BroadRegression, AllTrialsWithinLimits) {
  double sum9 = 0.0;
  double sum6 = 0.0;
  double sum_madgwick9 = 0.0;
  int n = 0;
  for (const TrialLimit& lim : kLimits) {
    std::string path;
    for (const auto& entry : std::filesystem::directory_iterator(broad_dir())) {
      const std::string name = entry.path().filename().string();
      if (name.rfind(lim.prefix, 0) == 0 && name.find(".csv") != std::string::npos) path = entry.path();
    }
    ASSERT_FALSE(path.empty()) << "trial " << lim.prefix << " missing in " << broad_dir();
    BroadTrial trial;
    std::string error;
    ASSERT_TRUE(read_broad_csv(path, &trial, &error)) << error;
    ASSERT_FALSE(trial.evaluated.empty()) << path << " has no ground truth columns";

    ImuFilter f9;
    ImuFilter f6;
    f6.set_use_mag(false);
    Madgwick madgwick;
    std::vector<glm::quat> e9;
    std::vector<glm::quat> e6;
    std::vector<glm::quat> em;
    for (const auto& s : trial.samples) {
      f9.update(s);
      f6.update(s);
      madgwick.update(s);
      e9.push_back(f9.quat_9d());
      e6.push_back(f6.quat_6d());
      em.push_back(madgwick.quat());
    }
    const double r9 = total_rmse_deg(e9, trial, false);
    const double r6 = total_rmse_deg(e6, trial, true);
    const double rm = total_rmse_deg(em, trial, false);
    std::printf("%-4s 9D %.2f  6D %.2f  (our Madgwick 9D %.2f)\n", lim.prefix, r9, r6, rm);
    EXPECT_LE(r9, lim.max_9d_deg) << lim.prefix;
    EXPECT_LE(r6, lim.max_6d_deg) << lim.prefix;
    sum9 += r9;
    sum6 += r6;
    sum_madgwick9 += rm;
    ++n;
  }
  const double mean9 = sum9 / n;
  const double mean6 = sum6 / n;
  std::printf("mean 9D %.3f  6D %.3f  Madgwick 9D %.3f\n", mean9, mean6, sum_madgwick9 / n);
  EXPECT_LE(mean9, kMaxMean9d);
  EXPECT_LE(mean6, kMaxMean6d);
  EXPECT_LT(mean9, sum_madgwick9 / n) << "the filter must beat the baseline";
}

}  // namespace
}  // namespace proprio::fusion
