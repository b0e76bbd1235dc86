"""Kinematics against formulas written here from the source document (law of cosines, the DH-free
closed form), finite differences, and per-point calls of the vectorised functions."""
import math

import numpy as np
import pytest

import scarasim

RNG = np.random.default_rng(20261213)


@pytest.fixture(params=["irb910sc-0.45", "irb910sc-0.55", "irb910sc-0.65"])
def robot(request):
    return scarasim.Robot.preset(request.param)


def poses(robot, n):
    return RNG.uniform(robot.q_min, robot.q_max, size=(n, 2))


def test_fk_is_the_source_formula(robot):
    L1, L2 = robot.lengths
    q = poses(robot, 1000)
    tip, elbow = robot.fk(q, elbow=True)
    x = L1 * np.cos(q[:, 0]) + L2 * np.cos(q[:, 0] + q[:, 1])
    y = L1 * np.sin(q[:, 0]) + L2 * np.sin(q[:, 0] + q[:, 1])
    np.testing.assert_allclose(tip, np.stack([x, y], axis=1), rtol=0, atol=1e-15)
    np.testing.assert_allclose(elbow, L1 * np.stack([np.cos(q[:, 0]), np.sin(q[:, 0])], axis=1), rtol=0, atol=1e-15)
    # By hand: stretched along +x, and (0, 90 deg): tip (L1, L2).
    np.testing.assert_allclose(robot.fk([0.0, 0.0]), [L1 + L2, 0.0], atol=1e-16)
    np.testing.assert_allclose(robot.fk([0.0, math.pi / 2]), [L1, L2], atol=1e-16)


def test_vectorised_results_equal_per_point_calls(robot):
    q = poses(robot, 50)
    qd = RNG.normal(size=(50, 2))
    qdd = RNG.normal(size=(50, 2))
    tau = RNG.normal(size=(50, 2))
    checks = {
        "fk": (robot.fk, (q,)),
        "jacobian": (robot.jacobian, (q,)),
        "jacobian_determinant": (robot.jacobian_determinant, (q,)),
        "tip_velocity": (robot.tip_velocity, (q, qd)),
        "mass_matrix": (robot.mass_matrix, (q,)),
        "coriolis": (robot.coriolis, (q, qd)),
        "coriolis_matrix": (robot.coriolis_matrix, (q, qd)),
        "gravity": (robot.gravity, (q,)),
        "friction": (robot.friction, (qd,)),
        "inverse_dynamics": (robot.inverse_dynamics, (q, qd, qdd)),
        "forward_dynamics": (robot.forward_dynamics, (q, qd, tau)),
        "kinetic_energy": (robot.kinetic_energy, (q, qd)),
        "potential_energy": (robot.potential_energy, (q,)),
        "total_energy": (robot.total_energy, (q, qd)),
    }
    for name, (f, args) in checks.items():
        whole = np.asarray(f(*args))
        assert whole.shape[0] == 50, name
        for i in range(50):
            one = f(*(a[i] for a in args))
            assert np.array_equal(whole[i], one), (name, i)
            assert np.shape(one) == whole.shape[1:], name
    ik = robot.ik(robot.fk(q), elbow="both")
    for i in range(50):
        one = robot.ik(robot.fk(q[i]), elbow="both")
        for e in ("righty", "lefty"):
            assert np.array_equal(ik[e]["q"][i], one[e]["q"])
            assert ik[e]["status"][i] == one[e]["status"]
            assert ik[e]["ok"][i] == one[e]["ok"]


def test_broadcast_of_one_pose_against_many(robot):
    q = poses(robot, 20)
    qd = np.array([0.3, -0.2])
    qdd = RNG.normal(size=(20, 2))
    tau = robot.inverse_dynamics(q, qd, qdd)
    np.testing.assert_array_equal(tau, robot.inverse_dynamics(q, np.tile(qd, (20, 1)), qdd))
    assert robot.inverse_dynamics(q[0], qd, qdd[0]).shape == (2,)


def test_ik_is_the_law_of_cosines_and_fk_returns_the_point(robot):
    L1, L2 = robot.lengths
    q = poses(robot, 2000)
    q = q[np.abs(np.sin(q[:, 1])) > 1e-3]  # away from the singular poses, where the elbow is ambiguous
    xy = robot.fk(q)
    sol = robot.ik(xy, elbow="both")
    L = np.hypot(xy[:, 0], xy[:, 1])
    alpha = np.arccos(np.clip((L1**2 + L2**2 - L**2) / (2 * L1 * L2), -1, 1))
    beta = np.arccos(np.clip((L1**2 + L**2 - L2**2) / (2 * L1 * L), -1, 1))
    gamma = np.arctan2(xy[:, 1], xy[:, 0])
    seed = {"righty": (gamma - beta, math.pi - alpha), "lefty": (gamma + beta, alpha - math.pi)}
    for e, (t1, t2) in seed.items():
        s = sol[e]
        wrap = lambda a: np.angle(np.exp(1j * a))
        np.testing.assert_allclose(wrap(s["q"][:, 0] - t1), 0, atol=1e-7)
        np.testing.assert_allclose(s["q"][:, 1], t2, atol=1e-7)
        reached = s["ok"]
        np.testing.assert_allclose(robot.fk(s["q"][reached]), xy[reached], atol=1e-12)
        assert (s["status"][~reached] == "outside joint limit").all()
    assert (sol["righty"]["q"][:, 1] >= 0).all() and (sol["lefty"]["q"][:, 1] <= 0).all()
    # Each pose is one of its point's two solutions, and that one is within the limits.
    own = np.where(q[:, 1] > 0, 0, 1)
    mine = np.where(own[:, None] == 0, sol["righty"]["q"], sol["lefty"]["q"])
    np.testing.assert_allclose(np.angle(np.exp(1j * (mine - q))), 0, atol=1e-7)


def test_ik_status_of_unreachable_points():
    robot = scarasim.Robot.preset("irb910sc-0.45")  # L1 0.20, L2 0.25: a hole of radius 0.05
    sol = robot.ik(np.array([[0.46, 0.0], [0.0, 0.02], [0.3, 0.1]]), elbow="righty")
    assert list(sol["status"]) == ["beyond reach", "inside inner hole", "ok"]
    assert list(sol["ok"]) == [False, False, True]
    assert np.isfinite(sol["q"]).all()
    one = robot.ik([0.46, 0.0], elbow="lefty")
    assert one["status"] == "beyond reach" and one["ok"] is False and one["elbow"] == "lefty"
    # Behind the base within reach: the joint-1 limit of +-140 deg leaves one elbow only, or none.
    behind = robot.ik([-0.40, 0.0])
    assert not (behind["righty"]["ok"] and behind["lefty"]["ok"])
    bad = [behind[e] for e in ("righty", "lefty") if not behind[e]["ok"]]
    assert all(b["status"] == "outside joint limit" and b["violation"] > 0 for b in bad)


def test_jacobian_is_the_derivative_of_fk(robot):
    q = poses(robot, 200)
    J = robot.jacobian(q)
    h = 1e-6
    for k in range(2):
        dq = np.zeros(2)
        dq[k] = h
        fd = (robot.fk(q + dq) - robot.fk(q - dq)) / (2 * h)
        np.testing.assert_allclose(J[:, :, k], fd, atol=1e-9)
    L1, L2 = robot.lengths
    np.testing.assert_allclose(robot.jacobian_determinant(q), L1 * L2 * np.sin(q[:, 1]), atol=1e-15)
    np.testing.assert_allclose(np.linalg.det(J), robot.jacobian_determinant(q), atol=1e-14)
    qd = RNG.normal(size=(200, 2))
    np.testing.assert_allclose(robot.tip_velocity(q, qd), np.einsum("nij,nj->ni", J, qd), atol=1e-14)
    assert robot.jacobian_determinant([0.3, 0.0]) == 0.0  # stretched: singular


def test_envelope_cells_are_what_ik_reaches():
    robot = scarasim.Robot.preset("irb910sc-0.55")
    env = robot.envelope(cells=61)
    X, Y = np.meshgrid(env["x"], env["y"])  # [iy, ix]
    pts = np.stack([X.ravel(), Y.ravel()], axis=1)
    sol = robot.ik(pts)
    for e in ("righty", "lefty"):
        np.testing.assert_array_equal(env[e].ravel(), sol[e]["ok"], err_msg=e)
    assert env["righty"].any() and env["lefty"].any()
    curves = robot.envelope_boundary(samples=31)
    for c in curves:
        np.testing.assert_array_equal(c["points"], robot.fk(c["q"]))


def test_fk_and_ik_agree_with_the_cli(binary):
    """`scarasim fk` and `scarasim ik` print 10 significant digits: the module agrees to them."""
    import re
    from conftest import run_cli
    number = r"(-?[0-9.e+-]+)"
    for preset, q in [("irb910sc-0.55", (0.5, 0.6)), ("irb910sc-0.45", (-1.2, 2.0)), ("irb910sc-0.65", (2.0, -0.3))]:
        code, out, _ = run_cli(binary, "fk", q[0], q[1], "--rad", "--robot", preset)
        assert code == 0
        robot = scarasim.Robot.preset(preset)
        tip, elbow = robot.fk(np.array(q), elbow=True)
        got = re.search(r"tip\s+\(%s, %s\) m" % (number, number), out).groups()
        np.testing.assert_allclose(tip, [float(g) for g in got], rtol=1e-9, atol=1e-10)
        got = re.search(r"elbow\s+\(%s, %s\) m" % (number, number), out).groups()
        np.testing.assert_allclose(elbow, [float(g) for g in got], rtol=1e-9, atol=1e-10)
        det = float(re.search(r"det J\s+%s" % number, out).group(1))
        assert robot.jacobian_determinant(np.array(q)) == pytest.approx(det, rel=1e-9)
        xy = tip * 0.9
        code, out, _ = run_cli(binary, "ik", xy[0], xy[1], "--robot", preset)
        sol = robot.ik(xy)
        for e in ("righty", "lefty"):
            m = re.search(r"%s\s+q = \(%s, %s\) deg\s+ok" % (e, number, number), out)
            if sol[e]["ok"]:
                np.testing.assert_allclose(np.degrees(sol[e]["q"]), [float(g) for g in m.groups()], rtol=1e-9, atol=1e-8)
            else:
                assert m is None
    code, out, _ = run_cli(binary, "ik", 0.6, 0.1, "--elbow", "righty")
    assert code == 1 and "beyond reach" in out
    assert scarasim.Robot.preset("irb910sc-0.55").ik([0.6, 0.1], elbow="righty")["status"] == "beyond reach"
