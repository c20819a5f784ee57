// The suite's regression pins, in one place: numbers the code gave at one commit, kept so that a
// change shows. Each test's property (converges, stays Schur, reaches its target within the
// hold) stands on its own; a pin bounds how far a number may move from what was measured, and
// its comment says where the measurement came from. The figures the docs state are asserted
// where the docs write them (testing::expect_figure for docs/figures.md's rows,
// expect_table_cell for a page's table of runs: tests/support/doc_figures.h), not pinned here. When
// a pin fails: rerun the test (it prints the number), decide whether the change is meant, and if so
// write the new measurement and commit here.
#pragma once

#include <array>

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

// Regression.*: whole runs' end states, as `gymsim` printed them before plugins/ was split by
// concern (commit 65d1259; each test's comment has the command). The DDFC runs' values were taken
// again when a crossing stopped splitting its step unless a pulse starts there and when crossings
// were located in reduced turns (commits 75de627, ec3c2b5); they moved by 3e-6, the DDFC
// scenarios' convergence times by < 2e-6 s.
// kEndStateTol: on the machine the values were recorded on, the runs agree to the bit (each test
// prints the largest difference). Elsewhere glibc may choose other code paths for sin, cos and
// exp (its FMA variants), whose last bits can differ; over these runs (30 s at most, the law
// contracting or the free motion's exponents ~0.01 /s) a 1e-16 difference stays far below 1e-9,
// while any change of the physics, the step grid or a law moves these numbers by far more.
inline constexpr double kEndStateTol = 1e-9;

// gymsim run models/scenarios/ddfc-grm2.xml --duration 30
inline constexpr std::array<double, 6> kDdfcGrm2FinalState{0.5083635149629337, -0.27156021791989504,
                                                           0.5172091819215638, 9.092757417622021,
                                                           1.5467244989134474, 0.44632618705900745};
inline constexpr std::array<double, 6> kDdfcGrm2FixedPoint{-3.141592653589793,  0.273172203621028,
                                                           -0.2228839935615291, 5.417851069994531,
                                                           7.14796505712821,    -6.077770235572041};
inline constexpr int kDdfcGrm2Sections = 42;
inline constexpr double kDdfcGrm2StepNorm = 3.7180484078957914;
inline constexpr double kDdfcGrm2MaxAbsU = 445.4858947735478;
inline constexpr int kDdfcGrm2Pulses = 25;  // split steps and active sections: one per pulse
inline constexpr double kDdfcGrm2FirstActiveTime = 2.802098209802946;

// gymsim run models/scenarios/composite-chain4-hip.xml --duration 20
inline constexpr std::array<double, 8> kCompositeChain4HipFinalState{
    -0.004131624990715056, 0.00011961256700975296, 0.016242288175507255,  0.00020237526188994712,
    0.0010323798083161535, -2.975281535854805e-05, -0.004059008419553649, -5.040241464317782e-05};
inline constexpr double kCompositeChain4HipMaxAbsU = 48.46099706847867;
inline constexpr double kCompositeChain4HipMinHRatio = 0.03125080390243777;

// gymsim render models/scenarios/ddfc-grm2.xml --duration 12 --from 11.5 --size 320x240
inline constexpr std::array<double, 6> kRenderGrm2FinalState{
    -2.93665737163139, -0.2091956280460745, 0.36901480469168674,
    6.062705581011961, 5.322967040159242,   -4.111870851237176};
inline constexpr int kRenderGrm2Sections = 17;
inline constexpr int kRenderGrm2Frames = 30;

}  // namespace gymsim::testing::pins
