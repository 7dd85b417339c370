// The URDF reader: good files parse, bad ones say what is wrong.
#include <gtest/gtest.h>

#include "apm/robot/kinematic_chain.hpp"
#include "apm/robot/urdf.hpp"

using apm::robot::parseUrdf;

TEST(Urdf, ParsesJointsLimitsAndShapes) {
  const auto r = parseUrdf(R"(<robot name="r">
    <link name="a"><collision><origin xyz="0 0 0.5"/><geometry><box size="1 2 3"/></geometry></collision></link>
    <link name="b"/>
    <joint name="j" type="revolute"><parent link="a"/><child link="b"/>
      <origin xyz="1 0 0" rpy="0 0 1.5707963267948966"/><axis xyz="0 0 2"/>
      <limit lower="-1" upper="2" velocity="3" effort="1"/></joint></robot>)");
  ASSERT_TRUE(r.ok()) << r.error;
  ASSERT_EQ(r.model.joints.size(), 1u);
  const auto& j = r.model.joints[0];
  EXPECT_EQ(j.type, apm::robot::JointType::Revolute);
  EXPECT_DOUBLE_EQ(j.lower, -1.0);
  EXPECT_DOUBLE_EQ(j.velocity_limit, 3.0);
  EXPECT_NEAR(j.axis.z(), 1.0, 1e-12);
  EXPECT_NEAR((j.T_parent_joint * Eigen::Vector3d::UnitX()).y(), 1.0, 1e-12);
  ASSERT_EQ(r.model.findLink("a")->collisions.size(), 1u);
  EXPECT_DOUBLE_EQ(r.model.findLink("a")->collisions[0].box_size_m.y(), 2.0);

  const auto chain = apm::robot::KinematicChain::fromUrdf(r.model, "a", "b");
  ASSERT_TRUE(chain.ok()) << chain.error;
  EXPECT_EQ(chain.chain.dof(), 1);
  EXPECT_FALSE(apm::robot::KinematicChain::fromUrdf(r.model, "b", "a").ok());
}

TEST(Urdf, RejectsBadFiles) {
  EXPECT_NE(parseUrdf("<robot><link").error.find("not valid XML"), std::string::npos);
  EXPECT_FALSE(parseUrdf("<notarobot/>").ok());
  const auto unknown = parseUrdf(R"(<robot><link name="a"/>
    <joint name="j" type="fixed"><parent link="a"/><child link="zz"/></joint></robot>)");
  EXPECT_NE(unknown.error.find("unknown link"), std::string::npos) << unknown.error;
  const auto nolimit = parseUrdf(R"(<robot><link name="a"/><link name="b"/>
    <joint name="j" type="revolute"><parent link="a"/><child link="b"/></joint></robot>)");
  EXPECT_NE(nolimit.error.find("<limit>"), std::string::npos) << nolimit.error;
  const auto badxyz = parseUrdf(R"(<robot><link name="a"/><link name="b"/>
    <joint name="j" type="fixed"><parent link="a"/><child link="b"/><origin xyz="1 x 2"/></joint></robot>)");
  EXPECT_NE(badxyz.error.find("xyz"), std::string::npos) << badxyz.error;
  EXPECT_NE(apm::robot::loadUrdfFile("/nonexistent.urdf").error.find("cannot open"), std::string::npos);
}

// One root and one parent per link, yet not a tree: a cycle of joints beside the root (found by
// fuzz_urdf; walking up from "a" would never end).
TEST(Urdf, RejectsACycleBesideTheRoot) {
  const auto cycle = parseUrdf(R"(<robot><link name="base"/><link name="a"/><link name="b"/>
    <joint name="a_to_b" type="fixed"><parent link="a"/><child link="b"/></joint>
    <joint name="b_to_a" type="fixed"><parent link="b"/><child link="a"/></joint></robot>)");
  EXPECT_FALSE(cycle.ok());
  EXPECT_NE(cycle.error.find("cycle"), std::string::npos) << cycle.error;
}
