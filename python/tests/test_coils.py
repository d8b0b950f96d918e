"""`endonav coils field` against magpylib (an independent implementation of the exact loop
field, `magpylib.current.Circle`, from PyPI) at 1,000 random points of a configuration made
here; the coil-mode environment's action space."""

import numpy as np
import pytest

magpy = pytest.importorskip("magpylib")
from scipy.spatial.transform import Rotation  # noqa: E402  (a magpylib dependency)


def test_coils_field_equals_magpylib_at_random_points(endonav_cli, tmp_path):
    rng = np.random.default_rng(16)
    loops = []
    for _ in range(5):
        axis = rng.normal(size=3)
        axis /= np.linalg.norm(axis)
        loops.append(
            {
                "centre": rng.uniform(-0.12, 0.12, 3),
                "axis": axis,
                "radius": rng.uniform(0.02, 0.1),
                "current": rng.uniform(-50.0, 50.0),
            }
        )
    # The system file: one turn each, the current as given on the command line.
    lines = []
    for k, l in enumerate(loops):
        lines += [
            "[[coils]]",
            f'name = "c{k}"',
            "centre = [%r, %r, %r]" % tuple(float(x) for x in l["centre"]),
            "axis = [%r, %r, %r]" % tuple(float(x) for x in l["axis"]),
            f"radius = {float(l['radius'])!r}",
            "turns = 1",
            "max_current = 1000.0",
            "",
        ]
    (tmp_path / "system.toml").write_text("\n".join(lines))
    points = rng.uniform(-0.15, 0.15, (1000, 3))
    np.savetxt(tmp_path / "points.csv", points, delimiter=",", header="x,y,z", comments="", fmt="%.17g")
    currents = ",".join(repr(float(l["current"])) for l in loops)
    endonav_cli(
        "coils", "field", "--system", tmp_path / "system.toml", "--currents", currents,
        "--points", tmp_path / "points.csv", "--out", tmp_path / "field.csv",
    )
    out = np.genfromtxt(tmp_path / "field.csv", delimiter=",", names=True)
    assert len(out) == 1000
    np.testing.assert_array_equal(np.column_stack([out["x"], out["y"], out["z"]]), points)
    ours = np.column_stack([out["bx"], out["by"], out["bz"]])

    sources = []
    for l in loops:
        rot, _ = Rotation.align_vectors([l["axis"]], [[0.0, 0.0, 1.0]])
        sources.append(
            magpy.current.Circle(
                current=l["current"], diameter=2 * l["radius"], position=l["centre"], orientation=rot
            )
        )
    theirs = magpy.getB(sources, points, sumup=True)
    # magpylib's μ0 is the CODATA 2022 value as ours: B agrees to rounding of the elliptic
    # integrals (1e-9 relative, the shared reference's tolerance), at every point.
    err = np.linalg.norm(ours - theirs, axis=1) / np.linalg.norm(theirs, axis=1)
    assert err.max() < 1e-9, (err.max(), points[err.argmax()])
    # The gradient columns: symmetric and trace-free (∇×B = 0, ∇·B = 0).
    g = np.column_stack([out[n] for n in ["gxx", "gxy", "gxz", "gyx", "gyy", "gyz", "gzx", "gzy", "gzz"]]).reshape(-1, 3, 3)
    scale = np.abs(g).max(axis=(1, 2))
    assert (np.abs(g - g.transpose(0, 2, 1)).max(axis=(1, 2)) <= 1e-9 * scale).all()
    assert (np.abs(np.trace(g, axis1=1, axis2=2)) <= 1e-9 * scale).all()


def test_the_currents_mode_takes_one_current_per_coil():
    from endonav import VesselNavEnv

    spec = (
        '[anatomy]\nlength = 0.15\n[actuation]\nmode = "currents"\n'
        "workspace_origin = [-0.075, 0.0, -0.0015]\n"
        # The default target (x = 0.45 m) lies beyond the 15 cm vessel.
        "[task]\nduration = 0.01\ntarget = [0.12, 0.0, 0.0015]\n"
    )
    env = VesselNavEnv(spec=spec)
    assert env.action_space.shape == (6,)
    assert np.all(env.action_space.high == 30.0)
    env.reset(seed=0)
    obs, *_ = env.step(np.full(6, 5.0))
    assert obs.shape == env.observation_space.shape
    assert env._sim.currents() == [5.0] * 6


def six_coil_sources(currents):
    """The shipped six-coil preset (docs/coils.md: 10 cm loops of 600 turns, 15 cm out on each
    axis, each normal pointing into the workspace) as magpylib loops carrying `currents` [A]."""
    # Rotations taking magpylib's loop normal (+z) to each coil's normal.
    normals = [
        Rotation.from_euler("y", -90, degrees=True),  # x+: normal −x
        Rotation.from_euler("y", 90, degrees=True),  # x−: +x
        Rotation.from_euler("x", 90, degrees=True),  # y+: −y
        Rotation.from_euler("x", -90, degrees=True),  # y−: +y
        Rotation.from_euler("x", 180, degrees=True),  # z+: −z
        Rotation.identity(),  # z−: +z
    ]
    centres = 0.15 * np.array([[1, 0, 0], [-1, 0, 0], [0, 1, 0], [0, -1, 0], [0, 0, 1], [0, 0, -1]], dtype=float)
    return [
        magpy.current.Circle(current=600 * i, diameter=0.2, position=c, orientation=r)
        for i, c, r in zip(currents, centres, normals)
    ]


def test_the_field_mode_takes_the_gradient_and_the_field_direction():
    from endonav import VesselNavEnv

    origin = np.array([-0.075, 0.0, -0.0015])
    spec = (
        '[anatomy]\nlength = 0.15\n[actuation]\nmode = "field"\n'
        "workspace_origin = [-0.075, 0.0, -0.0015]\n"
        "[task]\nduration = 0.01\ntarget = [0.12, 0.0, 0.0015]\n"
    )
    env = VesselNavEnv(spec=spec)
    assert env.action_space.shape == (6,)
    np.testing.assert_array_equal(env.action_space.high, [1.0] * 6)
    # `[actuation] field` = 10 mT along the commanded direction, whatever its length, at the
    # robot's position at the step's start: the field of the solved currents there, from
    # magpylib, is 0.01 T · d/|d| (the solve meets B within 1e-9, magpylib agrees within 1e-9).
    # A zero direction falls back to the spec's rule: along the gradient command, +x here.
    for direction, want in [([0.5, 0.0, -0.5], [1.0, 0.0, -1.0]), ([0.0, 0.0, 0.0], [1.0, 0.0, 0.0])]:
        env.reset(seed=0)
        start = np.array(env.state()["position"]) + origin
        obs, *_ = env.step(np.array([0.05, 0.0, 0.0] + direction))
        assert obs.shape == env.observation_space.shape
        b = magpy.getB(six_coil_sources(env._sim.currents()), start, sumup=True)
        want = 0.01 * np.array(want) / np.linalg.norm(want)
        np.testing.assert_allclose(b, want, rtol=0, atol=1e-10)
