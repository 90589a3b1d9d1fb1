// The guarded image factor (rrs/image_factor_control.h): damped steps with the paper's
// fixed point, and a return to the best factor after a measurably less efficient iteration.
#include <gtest/gtest.h>

#include <cmath>

#include "core/error.h"
#include "rrs/image_factor_control.h"
#include "rrs/image_statistics.h"

namespace ears {
namespace {

IterationEstimate estimate(double cost, double variance, double relativeError = 0.01) {
    IterationEstimate e;
    e.cost = cost;
    e.variance = variance;
    e.varianceRelativeError = relativeError;
    e.imageFactor = std::sqrt(cost / variance);
    return e;
}

TEST(ImageFactorControl, PretrainingAndPaperModeTakeTheProposal) {
    ImageFactorControl guarded;
    EXPECT_DOUBLE_EQ(guarded.update(estimate(4, 16), 1.0, true).next, 0.5);
    ImageFactorControl paper(FactorControl::Paper);
    EXPECT_DOUBLE_EQ(paper.update(estimate(4, 16), 1.0, false).next, 0.5);
    EXPECT_DOUBLE_EQ(paper.update(estimate(4, 100), 0.5, false).next, 0.2);
}

TEST(ImageFactorControl, StepsAreDampedInLogSpaceWithThePapersFixedPoint) {
    ImageFactorControl control;
    // Used 1, proposes 0.25: the damped step goes half way in log space.
    EXPECT_NEAR(control.update(estimate(1, 16), 1.0, false).next, 0.5, 1e-12);
    // At the fixed point (proposal == used) it stays.
    ImageFactorControl at;
    EXPECT_NEAR(at.update(estimate(4, 16), 0.5, false).next, 0.5, 1e-12);
    // Iterated against a constant proposal, the damped factor converges to it.
    ImageFactorControl iterate;
    double f = 1.0;
    for (int i = 0; i < 40; ++i) f = iterate.update(estimate(1, 1.0 / (0.3 * 0.3)), f, false).next;
    EXPECT_NEAR(f, 0.3, 1e-9);
}

TEST(ImageFactorControl, AMeasurablyWorseIterationReturnsToTheBestFactor) {
    ImageFactorControl control;
    // Iteration A with factor 0.8: efficiency 1 / (4 * 10) = 0.025.
    const double afterA = control.update(estimate(4, 10), 0.8, false).next;
    EXPECT_FALSE(control.update(estimate(4, 10), 0.8, false).rejected);
    // Iteration B with a lower factor: cost halves but V triples, efficiency 1/60 < 1/40,
    // far beyond two standard errors of 1 %: back to A's factor.
    const FactorDecision b = control.update(estimate(2, 30), afterA * 0.5, false);
    EXPECT_TRUE(b.rejected);
    EXPECT_DOUBLE_EQ(b.next, 0.8);
    EXPECT_DOUBLE_EQ(control.bestFactor(), 0.8);
    EXPECT_DOUBLE_EQ(control.bestEfficiency(), 1.0 / 40);
}

TEST(ImageFactorControl, ADropWithinTheNoiseIsAccepted) {
    ImageFactorControl control;
    control.update(estimate(4, 10, 0.1), 0.8, false);
    // 10 % less efficient, but V's measurements carry 10 % relative errors each: the margin
    // is 2 sqrt(0.1^2 + 0.1^2) = 28 %.
    const FactorDecision d = control.update(estimate(4, 11, 0.1), 0.7, false);
    EXPECT_FALSE(d.rejected);
    EXPECT_NEAR(d.next, std::sqrt(0.7 * std::sqrt(4.0 / 11)), 1e-12);
    // The best stays the better iteration's.
    EXPECT_DOUBLE_EQ(control.bestFactor(), 0.8);
}

TEST(ImageFactorControl, UnmeasuredIterationsKeepTheFactor) {
    ImageFactorControl control;
    IterationEstimate empty;
    empty.imageFactor = NAN;
    EXPECT_DOUBLE_EQ(control.update(empty, 0.6, false).next, 0.6);
}

TEST(ImageFactorControl, NamesParse) {
    EXPECT_EQ(parseFactorControl("paper"), FactorControl::Paper);
    EXPECT_EQ(parseFactorControl("guarded"), FactorControl::Guarded);
    EXPECT_THROW(parseFactorControl("fast"), InputError);
    EXPECT_STREQ(factorControlName(FactorControl::Paper), "paper");
}

}  // namespace
}  // namespace ears
