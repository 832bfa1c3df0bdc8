"""Following a timed joint path: interpolation, braking into the ends, going back."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from costeer.execution.follow import PathFollower
from costeer.geometry import Pose
from costeer.motion.online import JointPath


def _path(n: int = 11, length_m: float = 0.5) -> JointPath:
    q = np.linspace([0.0, 0.0], [1.0, -2.0], n)
    poses = tuple(Pose.from_xyz_rpy([x, 0.0, 0.5]) for x in np.linspace(0, length_m, n))
    times = np.linspace(0.0, 5.0, n)
    return JointPath(("a", "b"), q, poses, times)


def test_at_hits_the_samples_and_clamps_beyond_the_ends() -> None:
    p = _path()
    for i in (0, 3, 10):
        q, T = p.at(float(p.time_s[i]))
        assert np.allclose(q, p.q[i]) and T.isclose(p.T_w_link[i], 1e-12, 1e-12)
    assert np.allclose(p.at(-1.0)[0], p.q[0]) and np.allclose(p.at(99.0)[0], p.q[-1])


@given(st.floats(0.0, 5.0))
@settings(max_examples=50, deadline=None)
def test_at_interpolates_between_neighbouring_samples(t: float) -> None:
    p = _path()
    q, T = p.at(t)
    i = min(int(np.searchsorted(p.time_s, t, side="right")) - 1, len(p.time_s) - 2)
    lo, hi = np.minimum(p.q[i], p.q[i + 1]), np.maximum(p.q[i], p.q[i + 1])
    assert np.all(q >= lo - 1e-12) and np.all(q <= hi + 1e-12)
    x = T.translation_m[0]
    assert p.T_w_link[i].translation_m[0] - 1e-12 <= x <= p.T_w_link[i + 1].translation_m[0] + 1e-12


def test_full_rate_reaches_the_end_exactly_and_brakes_into_it() -> None:
    p = _path()
    f = PathFollower(p, ramp_s=0.3)
    steps, last = [], 0.0
    for _ in range(2000):
        f.advance(1.0, 0.01)
        steps.append(f.t_s - last)
        last = f.t_s
        if f.at_end:
            break
    assert f.at_end and f.t_s == pytest.approx(p.duration_s)
    assert np.allclose(f.here()[0], p.q[-1])
    moving = [s for s in steps if s > 0]
    assert max(moving[-5:]) < 0.5 * max(moving)  # it slowed down before the end
    f.advance(1.0, 0.01)  # pushing on at the end stays at the end
    assert f.t_s == pytest.approx(p.duration_s)


def test_zero_rate_holds_and_negative_rate_goes_back_to_the_start() -> None:
    f = PathFollower(_path(), ramp_s=0.3)
    for _ in range(150):
        f.advance(1.0, 0.01)
    here = f.t_s
    f.advance(0.0, 0.01)
    assert f.t_s == here
    for _ in range(2000):
        f.advance(-1.0, 0.01)
        if f.t_s == 0.0:
            break
    assert f.t_s == 0.0 and np.allclose(f.here()[0], _path().q[0])
