#include "engine/constraints/goal.h"

#include <gtest/gtest.h>

#include "engine/common/units.h"
#include "engine/model/loader.h"

namespace lama {
namespace {

class GoalTest : public ::testing::Test {
 protected:
  void SetUp() override {
    scene_ = LoadScene(std::string(LAMA_SOURCE_DIR) + "/scenes/enya15_parts.yaml");
    rod_ = scene_.FindPart("ROD");
    pin_ = scene_.FindPart("PIN");
    poses_.assign(scene_.parts.size(), RigidTransform());
    poses_[static_cast<std::size_t>(rod_)] =
        RigidTransform::FromAnglesOffset({0.1, 0.2, 0.3}, {1, 2, 3});
    const Part& rod = scene_.part(rod_);
    X_T_hole_ = poses_[static_cast<std::size_t>(rod_)] *
                rod.component(rod.FindComponent("PIN-END-HOLE")).X_PC;
  }
  // Puts the pin's frame (its axis is its z) at `X_hole_pin` in the hole's frame.
  void PlacePin(const RigidTransform& X_hole_pin) {
    poses_[static_cast<std::size_t>(pin_)] = X_T_hole_ * X_hole_pin;
  }
  bool Holds(const std::string& text) {
    return EvaluateGoal(sexpr::ReadOne(text, {"goal", 1, 1, {}}), scene_, poses_).met;
  }
  SceneModel scene_;
  int rod_ = -1, pin_ = -1;
  std::vector<RigidTransform> poses_;
  RigidTransform X_T_hole_;
};

TEST_F(GoalTest, CoaxialPinFitsIn) {
  PlacePin(RigidTransform());
  EXPECT_TRUE(Holds("(FITS-IN [PIN] [ROD SMALL-END-HOLE])"));
  EXPECT_TRUE(Holds("(FITS-IN [PISTON-PIN] [ROD SMALL-END])"));  // the solid names its hole
  // Turned end for end it still fits (ALIGNED- is allowed).
  PlacePin(RigidTransform(RotationX(kPi), Eigen::Vector3d::Zero()));
  EXPECT_TRUE(Holds("(FITS-IN [PIN] [ROD SMALL-END-HOLE])"));
}

TEST_F(GoalTest, RadialOffsetBeyondTheClearanceFails) {
  PlacePin(RigidTransform(Eigen::Vector3d(0.0004, 0, 0)));
  EXPECT_TRUE(Holds("(FITS-IN [PIN] [ROD SMALL-END-HOLE])"));
  PlacePin(RigidTransform(Eigen::Vector3d(0.01, 0, 0)));
  EXPECT_FALSE(Holds("(FITS-IN [PIN] [ROD SMALL-END-HOLE])"));
}

TEST_F(GoalTest, AxialPositionAndPartly) {
  // The pin (0.55 long) must cover the whole small end (0.16 long).
  PlacePin(RigidTransform(Eigen::Vector3d(0, 0, 0.1)));
  EXPECT_TRUE(Holds("(FITS-IN [PIN] [ROD SMALL-END-HOLE])"));
  PlacePin(RigidTransform(Eigen::Vector3d(0, 0, 0.3)));  // only 0.055 in of overlap
  EXPECT_FALSE(Holds("(FITS-IN [PIN] [ROD SMALL-END-HOLE])"));
  EXPECT_TRUE(Holds("(PARTLY (FITS-IN [PIN] [ROD SMALL-END-HOLE]))"));
  EXPECT_TRUE(Holds("(PARTLY (FITS-IN [PIN] [ROD SMALL-END-HOLE]) 0.05)"));
  EXPECT_FALSE(Holds("(PARTLY (FITS-IN [PIN] [ROD SMALL-END-HOLE]) 0.1)"));
  EXPECT_TRUE(Holds("(NOT (FITS-IN [PIN] [ROD SMALL-END-HOLE]))"));
}

TEST_F(GoalTest, TiltFails) {
  PlacePin(RigidTransform(RotationX(0.1), Eigen::Vector3d::Zero()));
  EXPECT_FALSE(Holds("(FITS-IN [PIN] [ROD SMALL-END-HOLE])"));
}

TEST_F(GoalTest, UnsupportedIsAnInputError) {
  PlacePin(RigidTransform());
  EXPECT_THROW(Holds("(LEFT-OF [PIN] [ROD])"), InputError);
  EXPECT_THROW(Holds("(FITS-IN [ROD] [PIN])"), InputError);
}

}  // namespace
}  // namespace lama
