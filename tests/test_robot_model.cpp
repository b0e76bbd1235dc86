#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "scarasim/core/error.hpp"
#include "test_support.hpp"

namespace scarasim {
namespace {

std::string rejection_key(const RobotParameters& p) {
    try {
        RobotModel model(p);
    } catch (const InputError& e) {
        return e.key();
    }
    return "<accepted>";
}

TEST(RobotModel, PresetsMatchThePublicFigures) {
    const struct { const char* name; double l1; } expected[] = {
        {"irb910sc-0.45", 0.20}, {"irb910sc-0.55", 0.30}, {"irb910sc-0.65", 0.40}};
    for (const auto& e : expected) {
        SCOPED_TRACE(e.name);
        auto p = find_preset(e.name);
        ASSERT_TRUE(p.has_value());
        RobotModel model(*p);
        EXPECT_DOUBLE_EQ(model.l1(), e.l1);
        EXPECT_DOUBLE_EQ(model.l2(), 0.25);
        EXPECT_NEAR(rad_to_deg(model.q_max()[0]), 140.0, 1e-12);
        EXPECT_NEAR(rad_to_deg(model.q_min()[1]), -150.0, 1e-12);
        EXPECT_NEAR(rad_to_deg((*p->max_velocity)[1]), 659.0, 1e-12);
        EXPECT_TRUE(model.gravity().isZero());
        for (int i = 0; i < 2; ++i) {  // rods about their centre (design note 2), not m L^2 / 3
            const Link& l = model.link(i);
            EXPECT_NEAR(l.inertia, l.mass * l.length * l.length / 12.0, 1e-15);
        }
    }
    EXPECT_EQ(default_preset_name(), "irb910sc-0.55");
    EXPECT_FALSE(find_preset("irb910sc-0.99").has_value());
}

TEST(RobotModel, ValidationNamesTheField) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    RobotParameters p = test::preset_parameters();
    EXPECT_EQ(rejection_key(p), "<accepted>");
    auto with = [&](auto change) { RobotParameters q = p; change(q); return rejection_key(q); };
    EXPECT_EQ(with([](auto& q) { q.links[0].length = 0.0; }), "robot.links[0].length");
    EXPECT_EQ(with([](auto& q) { q.links[1].length = -0.2; }), "robot.links[1].length");
    EXPECT_EQ(with([&](auto& q) { q.links[1].mass = nan; }), "robot.links[1].mass");
    EXPECT_EQ(with([](auto& q) { q.links[0].mass = 0.0; }), "robot.links[0].mass");
    EXPECT_EQ(with([](auto& q) { q.links[0].com = 0.31; }), "robot.links[0].com");
    EXPECT_EQ(with([](auto& q) { q.links[1].com = -1e-9; }), "robot.links[1].com");
    EXPECT_EQ(with([](auto& q) { q.links[1].inertia = -0.01; }), "robot.links[1].inertia");
    EXPECT_EQ(with([](auto& q) { q.links[0].inertia = INFINITY; }), "robot.links[0].inertia");
    EXPECT_EQ(with([](auto& q) { q.q_min[1] = q.q_max[1]; }), "robot.joint_limits[1]");
    EXPECT_EQ(with([&](auto& q) { q.q_max[0] = nan; }), "robot.joint_limits[0]");
    EXPECT_EQ(with([&](auto& q) { q.gravity[1] = nan; }), "robot.gravity[1]");
    EXPECT_EQ(with([](auto& q) { q.payload = -1.0; }), "robot.payload");
    EXPECT_EQ(with([](auto& q) { q.max_torque = Vec2(10.0, 0.0); }), "robot.max_torque[1]");
    EXPECT_EQ(with([](auto& q) { q.friction.coulomb[0] = -0.5; }), "robot.friction.coulomb[0]");
    // Boundary values that are allowed.
    EXPECT_EQ(with([](auto& q) { q.links[0].com = 0.0; q.links[1].com = q.links[1].length; q.links[1].inertia = 0.0; }),
              "<accepted>");
}

TEST(RobotModel, ErrorMessageCarriesPlaceKeyAndValue) {
    RobotParameters p = test::preset_parameters();
    p.links[1].mass = -4.0;
    try {
        RobotModel model(p);
        FAIL() << "accepted a negative mass";
    } catch (const InputError& e) {
        const InputError located = e.located("task.yaml", 7);
        EXPECT_EQ(std::string(located.what()), "task.yaml:7: robot.links[1].mass: -4 must be > 0");
    }
}

TEST(RobotModel, PayloadMergesIntoLinkTwoAsACompositeBody) {
    RobotParameters p = test::preset_parameters();
    p.payload = 3.0;
    RobotModel model(p);
    const CompositeLink& c = model.link2_with_payload();
    // By hand: m = 4 + 3 = 7; com = (4 * 0.125 + 3 * 0.25) / 7 = 1.25 / 7;
    // I = 4 * 0.25^2 / 12 + 4 (0.125 - com)^2 + 3 (0.25 - com)^2.
    const double com = 1.25 / 7.0;
    EXPECT_DOUBLE_EQ(c.mass, 7.0);
    EXPECT_DOUBLE_EQ(c.com, com);
    EXPECT_NEAR(c.inertia, 0.25 / 12.0 + 4.0 * std::pow(0.125 - com, 2) + 3.0 * std::pow(0.25 - com, 2), 1e-15);
}

}  // namespace
}  // namespace scarasim
