"""The station's perception: views for any authorised viewer, fits for the control holder."""

from __future__ import annotations

from collections.abc import Iterator
from pathlib import Path

import numpy as np
import pytest

from costeer.errors import InputError
from costeer.perception.views import CloudRequest, ImageRequest
from costeer.pipeline import load_inputs
from costeer.ui.app import OperatorStation
from costeer.ui.session import Session

pytestmark = pytest.mark.slow


@pytest.fixture(scope="module")
def station(kitchen: Path, cats_dir: Path) -> Iterator[OperatorStation]:
    world, library, _ = load_inputs(kitchen / "demo1.yaml", cats_dir)
    station = OperatorStation(Session(world, library, realtime=False), port=0)
    yield station
    station.close()


def _ray_to(point: np.ndarray, rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray]:
    """A click in the 3-D view from the station's initial camera, 1-2 cm off the point."""
    origin = np.array([-0.35, -1.35, 1.55])
    target = point + rng.uniform(-0.02, 0.02, 3)
    return origin, (target - origin) / np.linalg.norm(target - origin)


def test_any_viewer_gets_views_with_their_size(station: OperatorStation) -> None:
    image = station.request_view(7, ImageRequest("head", 256, 136, 50))
    assert 1000 < image.bytes < 10_000 and image.payload[:2] == b"\xff\xd8"  # a JPEG
    cloud = station.request_view(7, CloudRequest((0.2, -0.9, 0.5), (1.4, 0.9, 1.4)))
    assert cloud.shape[0] > 100


def test_fitting_needs_control_and_an_accepted_fit_moves_the_object(
        station: OperatorStation) -> None:
    truth = station.session.sim.body_pose("red_mug")
    origin, direction = _ray_to(truth.translation_m + np.array([0, 0, 0.05]),
                                np.random.default_rng(0))
    with pytest.raises(InputError, match="take control"):
        station.fit(3, "red_mug", origin, direction)
    assert station.lock.take(3)
    wrong = station.session.world.instance("red_mug").pose @ type(truth).from_xyz_rpy(
        [0.06, -0.04, 0.0])
    station.move_instance(3, "red_mug", wrong)
    fit = station.fit(3, "red_mug", origin, direction)
    assert np.linalg.norm(fit.T_world_object.translation_m - truth.translation_m) < 0.006
    with pytest.raises(InputError):
        station.accept_fit(4, "red_mug", fit)  # a watcher cannot accept it
    station.accept_fit(3, "red_mug", fit)
    fitted = station.session.world.instance("red_mug").pose
    assert np.linalg.norm(fitted.translation_m - truth.translation_m) < 0.006
    task = station.session.plan("(on red_mug lab_microwave)")
    assert task.found


def test_the_microwave_is_fitted_from_a_click_in_the_view(station: OperatorStation) -> None:
    station.lock.take(3)
    truth = station.session.sim.body_pose("lab_microwave")
    origin, direction = _ray_to(truth.translation_m + np.array([0, 0, 0.15]),
                                np.random.default_rng(1))
    fit = station.fit(3, "lab_microwave", origin, direction)
    assert np.linalg.norm(fit.T_world_object.translation_m - truth.translation_m) < 0.006
    assert set(station.fittable()) == {"lab_table", "lab_microwave", "red_mug"}
