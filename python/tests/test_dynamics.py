"""Dynamics against computations written here that do not share scarasim's derivation: M from the
links' centre-of-mass Jacobians, b from the Christoffel symbols of M (finite differences), g as the
gradient of the potential energy, and forward dynamics as a linear solve."""
import numpy as np
import pytest

import scarasim

RNG = np.random.default_rng(7)


@pytest.fixture(params=["horizontal", "vertical"])
def robot(request):
    extra = {"payload": 1.5, "friction": {"viscous": [0.2, 0.1], "coulomb": [0.3, 0.05], "smoothing": 0.01}}
    if request.param == "vertical":
        extra["gravity"] = [0.0, -9.81]
    return scarasim.Robot(preset="irb910sc-0.55", **extra)


def mass_matrix_from_links(p, q):
    """sum over bodies of m Jc^T Jc + I w^T w, with the payload a point mass at the tip."""
    (l1, l2) = p["links"]
    L1, L2 = l1["length"], l2["length"]
    out = np.zeros((len(q), 2, 2))
    for i, (a, b) in enumerate(q):
        s1, c1, s12, c12 = np.sin(a), np.cos(a), np.sin(a + b), np.cos(a + b)
        J1 = l1["com"] * np.array([[-s1, 0], [c1, 0]])
        J2 = np.array([[-L1 * s1 - l2["com"] * s12, -l2["com"] * s12], [L1 * c1 + l2["com"] * c12, l2["com"] * c12]])
        Jt = np.array([[-L1 * s1 - L2 * s12, -L2 * s12], [L1 * c1 + L2 * c12, L2 * c12]])
        w1, w2 = np.array([1.0, 0.0]), np.array([1.0, 1.0])
        out[i] = (l1["mass"] * J1.T @ J1 + l1["inertia"] * np.outer(w1, w1) + l2["mass"] * J2.T @ J2
                  + l2["inertia"] * np.outer(w2, w2) + p["payload"] * Jt.T @ Jt)
    return out


def test_mass_matrix_from_the_links(robot):
    q = RNG.uniform(-2, 2, size=(100, 2))
    np.testing.assert_allclose(robot.mass_matrix(q), mass_matrix_from_links(robot.parameters, q), rtol=1e-13, atol=1e-15)


def test_coriolis_from_christoffel_symbols(robot):
    q = RNG.uniform(-2, 2, size=(60, 2))
    qd = RNG.normal(size=(60, 2)) * 3
    h = 1e-6
    dM = []  # dM/dq_k
    for k in range(2):
        e = np.zeros(2)
        e[k] = h
        dM.append((robot.mass_matrix(q + e) - robot.mass_matrix(q - e)) / (2 * h))
    b = np.zeros((60, 2))
    for i in range(2):
        for j in range(2):
            for k in range(2):
                b[:, i] += (dM[k][:, i, j] - 0.5 * dM[i][:, j, k]) * qd[:, j] * qd[:, k]
    np.testing.assert_allclose(robot.coriolis(q, qd), b, atol=1e-8)
    np.testing.assert_allclose(np.einsum("nij,nj->ni", robot.coriolis_matrix(q, qd), qd), robot.coriolis(q, qd), atol=1e-13)
    # dM/dt - 2 C is skew-symmetric.
    Mdot = dM[0] * qd[:, 0, None, None] + dM[1] * qd[:, 1, None, None]
    S = Mdot - 2 * robot.coriolis_matrix(q, qd)
    np.testing.assert_allclose(S + np.transpose(S, (0, 2, 1)), 0, atol=1e-8)


def test_gravity_is_the_gradient_of_the_potential(robot):
    q = RNG.uniform(-2, 2, size=(60, 2))
    h = 1e-6
    grad = np.zeros((60, 2))
    for k in range(2):
        e = np.zeros(2)
        e[k] = h
        grad[:, k] = (robot.potential_energy(q + e) - robot.potential_energy(q - e)) / (2 * h)
    np.testing.assert_allclose(robot.gravity(q), grad, atol=1e-7)
    if not np.any(robot.parameters["gravity"]):
        assert not robot.gravity(q).any()


def test_inverse_and_forward_dynamics(robot):
    q = RNG.uniform(-2, 2, size=(100, 2))
    qd = RNG.normal(size=(100, 2))
    qdd = RNG.normal(size=(100, 2)) * 10
    M = robot.mass_matrix(q)
    rest = robot.coriolis(q, qd) + robot.gravity(q) + robot.friction(qd)
    tau = robot.inverse_dynamics(q, qd, qdd)
    np.testing.assert_allclose(tau, np.einsum("nij,nj->ni", M, qdd) + rest, rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(robot.forward_dynamics(q, qd, tau), qdd, rtol=1e-9, atol=1e-9)
    np.testing.assert_allclose(robot.forward_dynamics(q, qd, tau), np.linalg.solve(M, (tau - rest)[..., None])[..., 0],
                               rtol=1e-10, atol=1e-10)
    # Friction by the formula: viscous qd + coulomb tanh(qd / smoothing).
    f = robot.parameters["friction"]
    np.testing.assert_allclose(robot.friction(qd), f["viscous"] * qd + f["coulomb"] * np.tanh(qd / f["smoothing"]), atol=1e-15)


def test_energy(robot):
    q = RNG.uniform(-2, 2, size=(30, 2))
    qd = RNG.normal(size=(30, 2))
    T = 0.5 * np.einsum("ni,nij,nj->n", qd, robot.mass_matrix(q), qd)
    np.testing.assert_allclose(robot.kinetic_energy(q, qd), T, rtol=1e-13)
    np.testing.assert_allclose(robot.total_energy(q, qd), T + robot.potential_energy(q), rtol=1e-12, atol=1e-14)
    assert isinstance(robot.kinetic_energy([0.1, 0.2], [1.0, 0.0]), float)


def test_parameters_round_trip_and_overrides():
    base = scarasim.Robot.preset("irb910sc-0.65")
    again = scarasim.Robot(**base.parameters)
    for k, v in base.parameters.items():
        if isinstance(v, np.ndarray):
            np.testing.assert_array_equal(again.parameters[k], v)
    assert again.parameters["links"] == base.parameters["links"]
    r = scarasim.Robot(preset="irb910sc-0.65", links=[{}, {"mass": 2.5}], payload=3.0, max_torque=[10, 5])
    assert r.parameters["links"][1]["mass"] == 2.5
    assert r.parameters["links"][0] == base.parameters["links"][0]
    np.testing.assert_array_equal(r.parameters["max_torque"], [10, 5])
    assert scarasim.Robot(max_velocity=None).parameters["max_velocity"] is None
    assert scarasim.Robot().name == "irb910sc-0.55"  # the default preset
    assert list(scarasim.presets())[0] == "irb910sc-0.55"
