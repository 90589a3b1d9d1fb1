// The statistical helpers the other tests rely on, checked against known values.
#include <gtest/gtest.h>

#include "support/statistics.h"

namespace ears::test {
namespace {

TEST(StatisticsSupport, ChiSquareSurvivalMatchesTables) {
    // chi2(0.95 quantile) for 1 and 10 dof: 3.841 and 18.307.
    EXPECT_NEAR(chiSquareSurvival(3.841459, 1), 0.05, 1e-5);
    EXPECT_NEAR(chiSquareSurvival(18.307038, 10), 0.05, 1e-5);
}

TEST(StatisticsSupport, StudentTMatchesTables) {
    // Two-sided 5 % critical values: 12.706 (1 dof), 2.228 (10 dof), 2.042 (30 dof).
    EXPECT_NEAR(twoSidedStudentP(12.7062, 1), 0.05, 1e-5);
    EXPECT_NEAR(twoSidedStudentP(2.22814, 10), 0.05, 1e-5);
    EXPECT_NEAR(twoSidedStudentP(2.04227, 30), 0.05, 1e-5);
    EXPECT_NEAR(twoSidedStudentP(0, 5), 1.0, 1e-12);
}

TEST(StatisticsSupport, NormalAndSidak) {
    EXPECT_NEAR(twoSidedNormalP(1.959964), 0.05, 1e-6);
    EXPECT_NEAR(sidakLevel(0.01, 1), 0.01, 1e-12);
    EXPECT_NEAR(1 - std::pow(1 - sidakLevel(0.01, 2304), 2304), 0.01, 1e-9);
}

}  // namespace
}  // namespace ears::test
