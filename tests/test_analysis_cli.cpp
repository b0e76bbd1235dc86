// The analysis verbs and --json through the command line: every JSON object parsed back with
// nlohmann::json and its values checked against computations in the test (finite differences of fk's
// own output, a Newton–Euler recursion, FK of the IK answer); compare on crafted CSV files and folders;
// summary.json of two runs; exit codes.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <set>

#include "binary_support.hpp"
#include "json_support.hpp"
#include "scarasim/model/kinematics.hpp"
#include "scarasim/model/presets.hpp"
#include "test_support.hpp"

namespace scarasim {
namespace {

using test::CliResult;
using test::Json;
using test::parse_json_text;
namespace fs = std::filesystem;

CliResult run(std::vector<std::string> args) { return test::run_cli_in_process(std::move(args)); }

// Runs the command, expects exit `code`, parses stdout as one JSON object.
Json json_of(const std::vector<std::string>& args, int code = 0) {
    const CliResult r = run(args);
    std::string shown;
    for (const auto& a : args) shown += a + " ";
    EXPECT_EQ(r.code, code) << shown << "\n" << r.err;
    Json j;
    EXPECT_TRUE(parse_json_text(r.out, j, shown)) << r.err;
    EXPECT_TRUE(j.is_object()) << shown;
    return j;
}

Vec2 vec2(const Json& j) { return Vec2(j.at(0).get<double>(), j.at(1).get<double>()); }
Mat2 mat2(const Json& j) {
    Mat2 m;
    m << j.at(0).at(0).get<double>(), j.at(0).at(1).get<double>(), j.at(1).at(0).get<double>(), j.at(1).at(1).get<double>();
    return m;
}
std::string number(double v) {
    char b[64];
    std::snprintf(b, sizeof b, "%.17g", v);
    return b;
}

TEST(AnalysisCli, FkJsonKeysAndValues) {
    const Json j = json_of({"fk", "90", "-90", "--json"});
    EXPECT_EQ(test::keys_of(j), (std::set<std::string>{"robot", "q", "tip", "elbow", "det_j", "in_limits"}));
    EXPECT_NEAR(j.at("q").at(0).get<double>(), kPi / 2, 1e-15);  // radians in JSON
    EXPECT_LT((vec2(j.at("tip")) - Vec2(0.25, 0.30)).norm(), 1e-15);  // by hand: L2 along x, L1 along y
    EXPECT_LT((vec2(j.at("elbow")) - Vec2(0.0, 0.30)).norm(), 1e-15);
    EXPECT_NEAR(j.at("det_j").get<double>(), -0.30 * 0.25, 1e-15);
    EXPECT_EQ(j.at("in_limits"), true);
    EXPECT_EQ(json_of({"fk", "0", "170", "--json"}).at("in_limits"), false);
}

TEST(AnalysisCli, JacobianJsonIsTheFiniteDifferenceOfFkJson) {
    test::Sampler sampler(171);
    for (int i = 0; i < 20; ++i) {
        const Vec2 q = sampler.uniform2(-2.3, 2.3);
        const Json j = json_of({"jacobian", number(q[0]), number(q[1]), "--rad", "--json"});
        for (const char* key : {"robot", "q", "J", "det", "manipulability", "condition", "singular_values", "singular",
                                "singular_threshold", "inverse", "damping", "damped_inverse", "task_directions",
                                "joint_directions"})
            ASSERT_TRUE(j.contains(key)) << key << " in " << j.dump(2);
        // Each column of J from two fk --json runs, a central difference in the test.
        const double h = 1e-6;
        Mat2 fd;
        for (int k = 0; k < 2; ++k) {
            const Vec2 dq = Vec2::Unit(k) * h;
            const Vec2 plus = vec2(json_of({"fk", number((q + dq)[0]), number((q + dq)[1]), "--rad", "--json"}).at("tip"));
            const Vec2 minus = vec2(json_of({"fk", number((q - dq)[0]), number((q - dq)[1]), "--rad", "--json"}).at("tip"));
            fd.col(k) = (plus - minus) / (2 * h);
        }
        const Mat2 jac = mat2(j.at("J"));
        EXPECT_LT((jac - fd).cwiseAbs().maxCoeff(), 1e-8) << j.dump(2);
        EXPECT_NEAR(j.at("det").get<double>(), fd.determinant(), 1e-8);
        EXPECT_NEAR(j.at("manipulability").get<double>(), std::abs(fd.determinant()), 1e-8);
        const Vec2 s = vec2(j.at("singular_values"));
        EXPECT_NEAR(s[0] * s[1], std::abs(fd.determinant()), 1e-8);  // |det| = product of the singular values
        EXPECT_NEAR(s[0] * s[0] + s[1] * s[1], fd.squaredNorm(), 1e-8);  // Frobenius norm
        EXPECT_NEAR(j.at("condition").get<double>(), s[0] / s[1], 1e-9 * s[0] / s[1]);
        EXPECT_EQ(j.at("singular"), false);
        EXPECT_LT((mat2(j.at("inverse")) * jac - Mat2::Identity()).norm(), 1e-9);
    }
    const Json singular = json_of({"jacobian", "30", "0", "--json"});
    EXPECT_EQ(singular.at("singular"), true);
    EXPECT_TRUE(singular.at("inverse").is_null());
    EXPECT_TRUE(singular.at("condition").is_null());  // infinite
    EXPECT_EQ(singular.at("det"), 0.0);
    EXPECT_EQ(singular.at("singular_threshold"), 1e-3);
    // The text names the threshold and, near a singularity, shows the damped inverse.
    const CliResult text = run({"jacobian", "30", "0.01"});
    EXPECT_EQ(text.code, 0);
    EXPECT_NE(text.out.find("singular         yes (sigma_min"), std::string::npos) << text.out;
    EXPECT_NE(text.out.find("threshold 0.001 m"), std::string::npos) << text.out;
    EXPECT_NE(text.out.find("damped inverse"), std::string::npos) << text.out;
    EXPECT_EQ(run({"jacobian", "30", "60"}).out.find("damped inverse"), std::string::npos);
}

// The dynamics of the default preset at a state, by Newton–Euler in the test (payload 0, no gravity,
// no friction): the torque M qdd + b.
Vec2 newton_euler_tau(const RobotParameters& p, const Vec2& q, const Vec2& qd, const Vec2& qdd) {
    auto unit = [](double a) { return Vec2(std::cos(a), std::sin(a)); };
    auto perp = [](const Vec2& v) { return Vec2(-v.y(), v.x()); };
    auto cross = [](const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); };
    const Link &l1 = p.links[0], &l2 = p.links[1];
    const Vec2 u1 = unit(q[0]), u12 = unit(q[0] + q[1]);
    const double w1 = qd[0], w2 = qd[0] + qd[1], a1 = qdd[0], a2 = qdd[0] + qdd[1];
    const Vec2 e = l1.length * u1, c1 = l1.com * u1, c2 = e + l2.com * u12;
    const Vec2 acc_e = l1.length * (a1 * perp(u1) - w1 * w1 * u1);
    const Vec2 acc_c1 = l1.com * (a1 * perp(u1) - w1 * w1 * u1);
    const Vec2 acc_c2 = acc_e + l2.com * (a2 * perp(u12) - w2 * w2 * u12);
    const Vec2 f2 = l2.mass * acc_c2;
    const double tau2 = l2.inertia * a2 + cross(c2 - e, f2);
    return Vec2(l1.inertia * a1 + cross(c1, l1.mass * acc_c1) + cross(e, f2) + tau2, tau2);
}

TEST(AnalysisCli, DynamicsJsonAgreesWithNewtonEulerAndInvertsItself) {
    const RobotParameters p = test::preset_parameters();
    ASSERT_EQ(p.payload, 0.0);
    ASSERT_EQ(p.gravity, Vec2::Zero());
    test::Sampler sampler(172);
    for (int i = 0; i < 20; ++i) {
        const Vec2 q = sampler.uniform2(-2, 2), qd = sampler.uniform2(-3, 3), qdd = sampler.uniform2(-20, 20);
        const Json j = json_of({"dynamics", number(q[0]), number(q[1]), number(qd[0]), number(qd[1]), number(qdd[0]),
                                number(qdd[1]), "--rad", "--json"});
        EXPECT_EQ(test::keys_of(j), (std::set<std::string>{"robot", "given", "q", "qd", "qdd", "M", "C", "b", "g", "friction",
                                                           "tau", "kinetic_energy", "potential_energy"}));
        const Vec2 tau = vec2(j.at("tau"));
        EXPECT_LT((tau - newton_euler_tau(p, q, qd, qdd)).norm(), 1e-10) << j.dump(2);
        // M by columns and b from the recursion; T = 1/2 qd^T M qd with that M.
        Mat2 m;
        for (int k = 0; k < 2; ++k) m.col(k) = newton_euler_tau(p, q, Vec2::Zero(), Vec2::Unit(k));
        EXPECT_LT((mat2(j.at("M")) - m).norm(), 1e-12);
        EXPECT_LT((vec2(j.at("b")) - newton_euler_tau(p, q, qd, Vec2::Zero())).norm(), 1e-11);
        EXPECT_NEAR(j.at("kinetic_energy").get<double>(), 0.5 * qd.dot(m * qd), 1e-12);
        EXPECT_EQ(vec2(j.at("g")), Vec2::Zero());
        EXPECT_EQ(j.at("potential_energy"), 0.0);
        // --tau with that torque gives the acceleration back (forward of inverse).
        const Json back = json_of({"dynamics", number(q[0]), number(q[1]), number(qd[0]), number(qd[1]), "--tau",
                                   number(tau[0]), number(tau[1]), "--rad", "--json"});
        EXPECT_EQ(back.at("given"), "tau");
        EXPECT_LT((vec2(back.at("qdd")) - qdd).norm(), 1e-9 * (1 + qdd.norm())) << back.dump(2);
    }
}

TEST(AnalysisCli, DynamicsTextNamesEveryTerm) {
    const CliResult r = run({"dynamics", "30", "60", "10", "20", "5", "5"});
    EXPECT_EQ(r.code, 0) << r.err;
    for (const char* term : {"tau = M(q) qdd + b(q, qd) + g(q) + tau_f(qd)", "M(q)", "b(q, qd)", "g(q)", "tau_f(qd)",
                             "kinetic energy", "potential energy", "inverse dynamics"})
        EXPECT_NE(r.out.find(term), std::string::npos) << term << "\n" << r.out;
    EXPECT_NE(run({"dynamics", "30", "60", "0", "0", "--tau", "1", "2"}).out.find("forward dynamics"), std::string::npos);
}

TEST(AnalysisCli, IkJsonBothMethods) {
    const Json closed = json_of({"ik", "0.4", "0.1", "--json"});
    EXPECT_EQ(closed.at("method"), "closed_form");
    EXPECT_EQ(vec2(closed.at("point")), Vec2(0.4, 0.1));
    const RobotModel model(test::preset_parameters());
    ASSERT_EQ(closed.at("solutions").size(), 2u);
    for (const Json& s : closed.at("solutions")) {
        for (const char* key : {"elbow", "q", "status", "detail"}) ASSERT_TRUE(s.contains(key)) << s.dump();
        EXPECT_EQ(s.at("status"), "ok");
        EXPECT_LT((tip_position(model, vec2(s.at("q"))) - Vec2(0.4, 0.1)).norm(), 1e-12);
        EXPECT_EQ(s.at("elbow") == "righty", s.at("q").at(1).get<double>() >= 0);
    }
    const Json far = json_of({"ik", "0.7", "0", "--json"}, 1);
    EXPECT_EQ(far.at("solutions").at(0).at("status"), "beyond reach");
    EXPECT_EQ(json_of({"ik", "-0.35", "-0.05", "--elbow", "righty", "--json"}, 1).at("solutions").at(0).at("status"),
              "outside joint limit");

    // Numerical, from a start whose own descent stalls at a joint limit: converges after restarts.
    const Json n = json_of({"ik", "-0.35", "-0.05", "--method", "numerical", "--from", "-130", "60", "--trace", "--json"});
    EXPECT_EQ(n.at("method"), "numerical");
    EXPECT_EQ(n.at("status"), "ok");
    EXPECT_EQ(n.at("converged"), true);
    EXPECT_GE(n.at("restarts").get<int>(), 1);
    EXPECT_LT(n.at("error").get<double>(), 1e-13);
    EXPECT_LT((vec2(n.at("from")) - deg_to_rad(Vec2(-130, 60))).norm(), 1e-15);
    const Vec2 q = vec2(n.at("q"));
    EXPECT_LT((tip_position(model, q) - Vec2(-0.35, -0.05)).norm(), 1e-13);
    EXPECT_TRUE(within_joint_limits(model, q, 0.0));
    ASSERT_EQ(n.at("solutions").size(), 1u);
    EXPECT_EQ(n.at("solutions").at(0).at("elbow"), "lefty");  // the only in-limit one
    const Json& trace = n.at("trace");
    ASSERT_TRUE(trace.is_array());
    long steps = 0;
    for (const Json& it : trace) {
        for (const char* key : {"start", "iteration", "q", "error", "step", "damping", "accepted", "is_start"})
            ASSERT_TRUE(it.contains(key)) << it.dump();
        steps += it.at("is_start") ? 0 : 1;
    }
    EXPECT_EQ(steps, n.at("iterations").get<long>());
    EXPECT_EQ(vec2(trace.back().at("q")), q);

    // No in-limit solution: exit 1 and the reason.
    EXPECT_EQ(json_of({"ik", "0.7", "0", "--method", "numerical", "--json"}, 1).at("status"), "beyond reach");
    EXPECT_EQ(json_of({"ik", "0.01", "0", "--method", "numerical", "--json"}, 1).at("status"), "inside inner hole");
    const Json none = json_of({"ik", "0.7", "0", "--method", "numerical", "--json"}, 1);
    EXPECT_TRUE(none.at("solutions").empty());
    const CliResult text = run({"ik", "-0.35", "-0.05", "--method", "numerical", "--from", "-130", "60", "--trace"});
    EXPECT_EQ(text.code, 0);
    EXPECT_NE(text.out.find("restart"), std::string::npos) << text.out;
    EXPECT_NE(text.out.find("lambda [m]"), std::string::npos) << text.out;
}

TEST(AnalysisCli, PresetsEnvelopeAndCheckJson) {
    const Json p = json_of({"presets", "--json"});
    EXPECT_EQ(p.at("default"), default_preset_name());
    ASSERT_EQ(p.at("presets").size(), presets().size());
    for (size_t i = 0; i < presets().size(); ++i) {
        const Json& r = p.at("presets").at(i).at("robot");
        EXPECT_EQ(p.at("presets").at(i).at("name"), presets()[i].name);
        EXPECT_EQ(r.at("links").at(0).at("length"), presets()[i].parameters.links[0].length);
        EXPECT_NEAR(r.at("joint_limits_max").at(0).get<double>(), deg_to_rad(140.0), 1e-12);  // radians
    }
    const Json e = json_of({"envelope", "--json"});
    const double area = e.at("area").at("total").get<double>();
    const double annulus = kPi * (0.55 * 0.55 - 0.05 * 0.05);
    EXPECT_GT(area, 0.8 * annulus);  // the joint limits cut part of the annulus away
    EXPECT_LT(area, 1.02 * annulus);
    EXPECT_TRUE(e.at("png").is_null());  // --json alone draws nothing

    const std::string configs = test::kSource + "/configs/";
    const Json ok = json_of({"check", configs + "two_lines.yaml", "--json"});
    EXPECT_EQ(ok.at("status"), "ok");
    EXPECT_EQ(ok.at("plan").at("feasible"), true);
    EXPECT_TRUE(ok.at("plan").at("violations").empty());
    const CliResult bad = run({"check", configs + "unreachable.yaml", "--json"});
    EXPECT_EQ(bad.code, 1);
    EXPECT_EQ(bad.err.rfind("scarasim: failed: ", 0), 0u) << bad.err;  // errors still on stderr
    Json b;
    ASSERT_TRUE(parse_json_text(bad.out, b));
    EXPECT_EQ(b.at("status"), "failed");
    EXPECT_EQ(b.at("exit_code"), 1);
    ASSERT_FALSE(b.at("plan").at("violations").empty());
    for (const Json& v : b.at("plan").at("violations")) {
        for (const char* key : {"segment", "joint", "quantity", "value", "limit", "t_from", "t_to", "t_worst", "point", "message"})
            ASSERT_TRUE(v.contains(key)) << key << " in " << v.dump(2);
        EXPECT_LE(v.at("t_from").get<double>(), v.at("t_worst").get<double>());
        EXPECT_LE(v.at("t_worst").get<double>(), v.at("t_to").get<double>());
    }
    EXPECT_EQ(b.at("plan").at("violations").at(0).at("quantity"), "unreachable");
    EXPECT_EQ(b.at("plan").at("violations").at(0).at("segment"), 1);
    // Bad input in JSON mode: exit 2, the message on stderr, nothing on stdout.
    const CliResult missing = run({"check", "/nonexistent/task.yaml", "--json"});
    EXPECT_EQ(missing.code, 2);
    EXPECT_TRUE(missing.out.empty()) << missing.out;
    EXPECT_EQ(missing.err.rfind("scarasim: error: ", 0), 0u) << missing.err;
}

TEST(AnalysisCli, BadUsageOfTheNewVerbsIsExitTwo) {
    const std::vector<std::vector<std::string>> bad = {
        {"jacobian", "1"},
        {"jacobian", "x", "0"},
        {"jacobian", "1", "2", "3"},
        {"dynamics", "1", "2", "3"},
        {"dynamics", "1", "2", "3", "4", "5", "6", "7"},
        {"dynamics", "1", "2", "0", "0", "1", "1", "--tau", "1", "2"},
        {"dynamics", "1", "2", "--tau", "1"},
        {"dynamics", "1", "2", "--tau", "1", "inf"},
        {"dynamics", "1", "nan"},
        {"ik", "0.4", "0.1", "--trace"},
        {"ik", "0.4", "0.1", "--from", "0", "0"},
        {"ik", "0.4", "0.1", "--method", "newton"},
        {"ik", "0.4", "0.1", "--method", "numerical", "--elbow", "righty"},
        {"ik", "0.4", "0.1", "--method", "numerical", "--from", "0", "x"},
        {"compare", "a.csv", "b.csv", "--tol", "q1"},
        {"compare", "a.csv", "b.csv", "--tol", "q1=x"},
        {"compare", "a.csv", "b.csv", "--tol", "q1=1,-1"},
        {"envelope", "--json", "--csv", "-"},
        {"jacobian", "1", "2", "--jsn"},
    };
    for (const auto& args : bad) {
        const CliResult r = run(args);
        std::string shown;
        for (const auto& a : args) shown += "'" + a + "' ";
        EXPECT_EQ(r.code, 2) << shown << r.err;
        EXPECT_EQ(r.err.rfind("scarasim: error: ", 0), 0u) << shown << r.err;
        EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << shown << r.err;
        EXPECT_TRUE(r.out.empty()) << shown << r.out;
    }
    EXPECT_EQ(run({"jacobian", "-.5", "-90"}).code, 0);  // negative numbers are numbers
    EXPECT_EQ(run({"dynamics", "-30", "-60", "-1", "-2", "--tau", "-1", "-2"}).code, 0);
}

// ---------------------------------------------------------------- compare

class CompareCli : public test::TempFolderTest {
protected:
    std::string at(const std::string& name) const { return (dir / name).string(); }
};

TEST_F(CompareCli, TextColumnsToleranceColumnsAndWhere) {
    // batch.csv-like: text columns, an empty cell; a numeric column that differs by 1e-7 at t = 0.2.
    write("a.csv", "t,name,status,duration,x\n0,a,ok,1.5,1\n0.1,b,invalid,,2\n0.2,c,ok,2.5,3\n");
    write("b.csv", "t,name,status,duration,x\n0,a,ok,1.5,1\n0.1,b,invalid,,2\n0.2,c,ok,2.5,3.0000003\n");
    write("c.csv", "t,name,status,duration,x\n0,a,ok,1.5,1\n0.1,b,failed,,2\n0.2,c,ok,2.5,3\n");
    EXPECT_EQ(run({"compare", at("a.csv"), at("a.csv")}).code, 0);
    const CliResult differ = run({"compare", at("a.csv"), at("b.csv")});
    EXPECT_EQ(differ.code, 1);
    EXPECT_NE(differ.err.find("different: 1 values differ"), std::string::npos) << differ.err;
    // The column's own tolerance lets it pass; others keep the default.
    EXPECT_EQ(run({"compare", at("a.csv"), at("b.csv"), "--tol", "x=1e-6"}).code, 0);
    EXPECT_EQ(run({"compare", at("a.csv"), at("b.csv"), "--tol", "x=0,1e-6"}).code, 0);
    EXPECT_EQ(run({"compare", at("a.csv"), at("b.csv"), "--tol", "x=0,1e-8"}).code, 1);
    EXPECT_EQ(run({"compare", at("a.csv"), at("b.csv"), "--tol", "duration=1"}).code, 1);
    // A typo in --tol's column is bad input.
    const CliResult typo = run({"compare", at("a.csv"), at("b.csv"), "--tol", "xx=1"});
    EXPECT_EQ(typo.code, 2);
    EXPECT_NE(typo.err.find("no column 'xx'"), std::string::npos) << typo.err;

    const Json j = json_of({"compare", at("a.csv"), at("b.csv"), "--json"}, 1);
    EXPECT_EQ(j.at("equal"), false);
    const Json& cols = j.at("files").at(0).at("columns");
    ASSERT_EQ(cols.size(), 5u);
    std::map<std::string, Json> by_name;
    for (const Json& c : cols) by_name[c.at("column").get<std::string>()] = c;
    EXPECT_EQ(by_name["name"].at("kind"), "text");
    EXPECT_EQ(by_name["duration"].at("kind"), "mixed");
    EXPECT_EQ(by_name["x"].at("kind"), "number");
    EXPECT_EQ(by_name["status"].at("passed"), true);
    const Json& x = by_name["x"];
    EXPECT_EQ(x.at("passed"), false);
    EXPECT_EQ(x.at("failing"), 1);
    EXPECT_NEAR(x.at("max_difference").get<double>(), 3e-7, 1e-15);
    EXPECT_EQ(x.at("row"), 3);
    EXPECT_EQ(x.at("t"), 0.2);
    EXPECT_EQ(x.at("rtol"), 1e-9);

    // Text that differs: the column fails, the row is where.
    const Json t = json_of({"compare", at("a.csv"), at("c.csv"), "--json"}, 1);
    for (const Json& c : t.at("files").at(0).at("columns"))
        if (c.at("column") == "status") {
            EXPECT_EQ(c.at("passed"), false);
            EXPECT_EQ(c.at("text_differs"), true);
            EXPECT_EQ(c.at("row"), 2);
            EXPECT_EQ(c.at("a_value"), "'invalid'");
            EXPECT_EQ(c.at("b_value"), "'failed'");
        } else {
            EXPECT_EQ(c.at("passed"), true) << c.dump();
        }
    const CliResult table = run({"compare", at("a.csv"), at("c.csv")});
    EXPECT_NE(table.out.find("FAIL (1 cells)"), std::string::npos) << table.out;
}

TEST_F(CompareCli, TwoFoldersEveryCsvAndTheFilesInOnlyOne) {
    fs::create_directories(dir / "golden" / "task");
    fs::create_directories(dir / "new" / "task");
    write("golden/batch.csv", "index,name,status\n0,task,ok\n");
    write("new/batch.csv", "index,name,status\n0,task,ok\n");
    write("golden/task/sim.csv", "t,q1\n0,1\n0.001,1.5\n");
    write("new/task/sim.csv", "t,q1\n0,1\n0.001,1.5000001\n");
    write("golden/task/notes.txt", "not a CSV");
    EXPECT_EQ(run({"compare", at("golden"), at("new"), "--rtol", "1e-6"}).code, 0);
    const Json differ = json_of({"compare", at("golden"), at("new"), "--json"}, 1);
    ASSERT_EQ(differ.at("files").size(), 2u);
    EXPECT_EQ(differ.at("files").at(0).at("file"), "batch.csv");
    EXPECT_EQ(differ.at("files").at(0).at("equal"), true);
    EXPECT_EQ(differ.at("files").at(1).at("file"), "task/sim.csv");
    EXPECT_EQ(differ.at("files").at(1).at("equal"), false);
    // A file in one folder only fails the comparison and is named.
    write("golden/task/plan.csv", "t,q1\n0,1\n");
    write("new/extra.csv", "a\n1\n");
    const Json only = json_of({"compare", at("golden"), at("new"), "--rtol", "1e-6", "--json"}, 1);
    EXPECT_EQ(only.at("only_in_a"), Json::array({"task/plan.csv"}));
    EXPECT_EQ(only.at("only_in_b"), Json::array({"extra.csv"}));
    const CliResult text = run({"compare", at("golden"), at("new"), "--rtol", "1e-6"});
    EXPECT_EQ(text.code, 1);
    EXPECT_NE(text.out.find("task/plan.csv: only in"), std::string::npos) << text.out;
    // --tol for a column no file has; a folder without CSV files; a folder that does not exist.
    EXPECT_EQ(run({"compare", at("golden"), at("new"), "--tol", "q9=1"}).code, 2);
    fs::create_directories(dir / "empty1");
    fs::create_directories(dir / "empty2");
    EXPECT_EQ(run({"compare", at("empty1"), at("empty2")}).code, 2);
    EXPECT_EQ(run({"compare", at("golden"), at("nope")}).code, 2);
}

// ---------------------------------------------------------------- summary.json

TEST_F(CompareCli, SummaryJsonOfTwoRunsDiffersOnlyInTiming) {
    const std::string task = test::kSource + "/configs/two_lines.yaml";
    Json first, second;
    for (Json* s : {&first, &second}) {
        const CliResult r = run({"run", task, "-o", at("out"), "--no-plots", "-q"});
        ASSERT_EQ(r.code, 0) << r.err;
        ASSERT_TRUE(test::parse_json_file(dir / "out" / "summary.json", *s));
        ASSERT_TRUE(test::is_summary(*s));
    }
    ASSERT_TRUE(first.at("timing").at("simulation_wall_time").is_number());
    first.erase("timing");
    second.erase("timing");
    EXPECT_EQ(first, second) << Json::diff(first, second).dump(2);
    // The columns of each CSV file, in the file's order, with their units.
    const std::string header = test::slurp(dir / "out" / "sim.csv").substr(0, test::slurp(dir / "out" / "sim.csv").find('\n'));
    std::string names;
    for (const Json& c : first.at("columns").at("sim.csv")) names += (names.empty() ? "" : ",") + c.at("name").get<std::string>();
    EXPECT_EQ(names, header);
    std::map<std::string, std::string> unit;
    for (const Json& c : first.at("columns").at("plan.csv")) unit[c.at("name")] = c.at("unit");
    EXPECT_EQ(unit["t"], "s");
    EXPECT_EQ(unit["q1"], "rad");
    EXPECT_EQ(unit["qd2"], "rad/s");
    EXPECT_EQ(unit["tau1"], "N m");
    EXPECT_EQ(unit["det_j"], "m^2");
}

}  // namespace
}  // namespace scarasim
