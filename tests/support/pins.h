// The suite's regression pins, in one place: numbers the code gave at one commit, kept so that a
// change shows. Each test's property (converges, stays Schur, reaches its target within the
// hold) stands on its own; a pin bounds how far a number may move from what was measured, and
// its comment says where the measurement came from. End states of whole runs are pinned in
// tests/regression_test.cc; the figures the docs state are asserted from docs/figures.md
// (testing::expect_figure). When a pin fails: rerun the test (it prints the number), decide
// whether the change is meant, and if so write the new measurement and commit here.
#pragma once

namespace gymsim::testing::pins {

// DdfcRun.*WithinAHundredNewtonMetres: time to converge [s] with u_max = 100 N m, each limit the
// time measured at commit e4b0014 plus 13-20 %
inline constexpr double kFastCase1Limit = 33;   // measured 27.49 s, ddfc-grm1-case1-fast.xml
inline constexpr double kFastGrm2Limit = 55;    // measured 48.69 s, ddfc-grm2-fast.xml
inline constexpr double kFastCase2Limit = 130;  // measured 114.84 s, ddfc-grm1-case2-fast.xml

// CompositeRun.Chain4ShippedScenariosConverge: within 1e-6 [s]; measured at e4b0014 46.39 s
// (composite-chain4.xml, first joint) and 58.81 s (composite-chain4-hip.xml, the hip)
inline constexpr double kChain4Settle = 60;

// CompositeRun.StepLikeTargetsAreEachReachedWithinTheirHold: each target within 1e-2 after
// its start [s] (the hold is 30 s); measured at e4b0014 17.50, 16.15 and 21.33 s
inline constexpr double kStepLikeSettle = 25;

// CompositeRun.Chain4FromPointOneOffInEveryJoint: of the 16 sign patterns 0.1 rad off upright,
// those the first joint as centre brings upright; measured 6 at e4b0014 (the test says which)
inline constexpr int kChain4FirstJointConverged = 6;

// DdfcDesignModel.TheNominalLawOnAPlantIsAssessedAtThePlantsOrbit, measured at e4b0014 (the
// test's print), to kAssessmentTol: the spectral radius of the nominal law on the plant with
// the torso, or the legs, 5 % heavier, and the legs' plant's orbit (qd2, qd3) at qd1 = 7.483
inline constexpr double kTorsoRadius = 0.808717;
inline constexpr double kLegsRadius = 1.185668;
inline constexpr double kLegsOrbitQd2 = -1.888849;
inline constexpr double kLegsOrbitQd3 = 9.623573;
// the shooting's return tolerance (1e-6) and the finite-difference Jacobians' error (~1e-6 in a
// multiplier) lie below it; another orbit or another A moves these by far more
inline constexpr double kAssessmentTol = 1e-4;

// Shoot.OfSeveralOrbitsTheStraightBodyOneIsReturnedAndTheOthersListed: the straight-body
// orbit's (qd2, qd3) of the test's seeded random gymnast at qd1 = 8.3, measured at e4b0014
// (the test's print), to kOrbitTol (the shooting returns to 1e-6; another orbit of the family
// or another seed moves them by 0.01 and more)
inline constexpr double kStraightOrbitQd2 = -0.516707;
inline constexpr double kStraightOrbitQd3 = -1.338423;
inline constexpr double kOrbitTol = 1e-4;

}  // namespace gymsim::testing::pins
