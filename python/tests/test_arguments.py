"""Bad arguments raise ValueError or TypeError naming the argument; bad parameters InputError with its key."""
import numpy as np
import pytest

import scarasim


@pytest.fixture
def robot():
    return scarasim.Robot.preset("irb910sc-0.55")


@pytest.mark.parametrize("q, message", [
    (np.zeros(3), r"q must have shape \(2,\) or \(n, 2\); got shape \(3,\)"),
    (np.zeros((4, 3)), r"got shape \(4, 3\)"),
    (np.zeros((2, 2, 2)), r"got shape \(2, 2, 2\)"),
    (np.zeros(()), r"got shape \(\)"),
])
def test_wrong_shape(robot, q, message):
    with pytest.raises(ValueError, match=message):
        robot.fk(q)


def test_nan_and_infinity_are_named_with_their_index(robot):
    q = np.zeros((5, 2))
    q[3, 1] = np.nan
    with pytest.raises(ValueError, match=r"q\[3, 1\] is nan; expected finite numbers \[rad\]"):
        robot.fk(q)
    with pytest.raises(ValueError, match=r"qd\[0\] is inf"):
        robot.inverse_dynamics([0, 0], [np.inf, 0], [0, 0])
    with pytest.raises(ValueError, match=r"xy\[1\] is -inf"):
        robot.ik([0.3, -np.inf])


@pytest.mark.parametrize("q", [np.zeros(2, dtype=complex), np.array(["0", "1"]), np.array([True, False]),
                               np.array([object(), object()]), "ab", None])
def test_wrong_dtype(robot, q):
    with pytest.raises(TypeError, match=r"q (must hold real numbers|is None)"):
        robot.fk(q)


def test_other_real_dtypes_and_layouts_are_converted(robot):
    q = np.random.default_rng(3).uniform(-2, 2, size=(40, 2))
    want = robot.fk(q)
    np.testing.assert_array_equal(robot.fk(q.astype(np.float32)), robot.fk(q.astype(np.float32).astype(np.float64)))
    np.testing.assert_array_equal(robot.fk(np.asfortranarray(q)), want)
    np.testing.assert_array_equal(robot.fk(q[::2]), want[::2])
    wide = np.zeros((40, 4))
    wide[:, 1:3] = q
    np.testing.assert_array_equal(robot.fk(wide[:, 1:3]), want)
    np.testing.assert_array_equal(robot.fk([[0, 1], [2, 3]]), robot.fk(np.array([[0.0, 1.0], [2.0, 3.0]])))
    assert robot.fk(np.zeros((0, 2))).shape == (0, 2)


def test_rows_must_agree(robot):
    with pytest.raises(ValueError, match="q has 3, qd has 4"):
        robot.inverse_dynamics(np.zeros((3, 2)), np.zeros((4, 2)), np.zeros(2))


def test_bad_choices(robot):
    with pytest.raises(ValueError, match="elbow must be righty, lefty or both; got 'up'"):
        robot.ik([0.3, 0.1], elbow="up")
    with pytest.raises(TypeError):
        robot.fk([0, 0], 1, 2)


def test_robot_parameters_are_checked():
    with pytest.raises(TypeError, match="unknown parameter 'lenght'"):
        scarasim.Robot(lenght=1)
    with pytest.raises(TypeError, match=r"links\[1\]: unknown parameter 'mas'"):
        scarasim.Robot(links=[{}, {"mas": 1}])
    with pytest.raises(scarasim.InputError) as e:
        scarasim.Robot(payload=-1.0)
    assert e.value.key == "robot.payload" and e.value.file is None and e.value.line is None
    assert "must be >= 0" in str(e.value)
    with pytest.raises(scarasim.InputError) as e:
        scarasim.Robot(links=[{"com": 0.5}, {}])
    assert e.value.key == "robot.links[0].com"
    with pytest.raises(scarasim.InputError) as e:
        scarasim.Robot.preset("irb910sc-0.99")
    assert e.value.key == "robot.preset" and "irb910sc-0.55" in str(e.value)
    assert isinstance(e.value, ValueError) and isinstance(e.value, scarasim.Error)
    with pytest.raises(ValueError, match=r"joint_limits must have shape \(2, 2\)"):
        scarasim.Robot(joint_limits=[1, 2])
    with pytest.raises(ValueError, match="payload is nan"):
        scarasim.Robot(payload=float("nan"))
    with pytest.raises(TypeError, match="links must be a sequence of two mappings"):
        scarasim.Robot(links=3)
    with pytest.raises(TypeError, match=r"links\[0\] must be a dict"):
        scarasim.Robot(links=[1, 2])
    with pytest.raises(TypeError, match="friction must be a dict"):
        scarasim.Robot(friction=[0, 0])
    with pytest.raises(TypeError, match="payload must be a real number"):
        scarasim.Robot(payload="heavy")


def test_docstrings_with_units():
    for name in ["fk", "ik", "jacobian", "mass_matrix", "coriolis", "gravity", "inverse_dynamics", "forward_dynamics",
                 "time_optimal", "envelope"]:
        doc = getattr(scarasim.Robot, name).__doc__
        assert doc and "[" in doc, name
    for f in [scarasim.plan, scarasim.simulate, scarasim.check, scarasim.run, scarasim.load_task]:
        assert f.__doc__ and len(f.__doc__) > 60


def test_stub_names_every_public_name(source_dir):
    import ast
    tree = ast.parse((source_dir / "python" / "scarasim" / "__init__.pyi").read_text())
    top = {n.name for n in tree.body if isinstance(n, (ast.FunctionDef, ast.ClassDef))}
    for name in scarasim.__all__:
        if name != "__version__":
            assert name in top, name
    robot = next(n for n in tree.body if isinstance(n, ast.ClassDef) and n.name == "Robot")
    stubbed = {n.name for n in robot.body if isinstance(n, ast.FunctionDef)}
    public = {n for n in dir(scarasim.Robot) if not n.startswith("_")}
    assert public <= stubbed, public - stubbed
