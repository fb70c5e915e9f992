"""The simulated robot keeps the speed zones' caps, whichever controller drives it."""

from __future__ import annotations

import math

import numpy as np
import pytest

from clearnav.control import CONTROLLERS, make_controller
from clearnav.grid import NavigationMap, OccupancyGrid, SpeedZone, Zones, speed_cap_at
from clearnav.sim import RobotState, SimOutcome, simulate

SLOW = SpeedZone([[4.0, 0.0], [6.0, 0.0], [6.0, 2.0], [4.0, 2.0]], max_speed_m_s=0.3, name="aisle")
HALF = SpeedZone([[7.0, 0.0], [8.0, 0.0], [8.0, 2.0], [7.0, 2.0]], speed_percent=20, name="fifth")
ZONES = Zones(speed=(SLOW, HALF))


def _run(controller: str, zones: Zones | None):  # type: ignore[no-untyped-def]
    grid = OccupancyGrid(np.zeros((40, 220), dtype=bool), resolution_m=0.05)
    nav = NavigationMap.build(grid, robot_radius_m=0.2, zones=zones)
    path = np.column_stack([np.linspace(1.0, 10.0, 181), np.full(181, 1.0)])
    ctrl = make_controller(controller, world=nav)
    return simulate(nav, path, ctrl, RobotState(x_m=1.0, y_m=1.0, yaw_rad=0.0))


@pytest.mark.parametrize("controller", list(CONTROLLERS))
def test_the_robot_never_exceeds_the_cap_inside_a_speed_zone_and_is_faster_outside(
    controller: str,
) -> None:
    res = _run(controller, ZONES)
    assert res.outcome is SimOutcome.REACHED, res.summary()
    t = res.trace
    # The recorded cap is the exact cap at each pose, and the speed keeps it.
    for k in range(1, len(t)):
        cap = speed_cap_at(ZONES, float(t.x_m[k]), float(t.y_m[k]), max_speed_m_s=1.0)
        assert res.speed_cap_m_s[k] == cap
        assert abs(t.v_mps[k]) <= cap + 1e-9
    assert res.speed_over_cap_m_s == 0.0
    in_slow = (t.x_m >= 4.0) & (t.x_m <= 6.0)
    in_half = (t.x_m >= 7.0) & (t.x_m <= 8.0)
    outside = ~in_slow & ~in_half
    assert in_slow.sum() > 10 and in_half.sum() > 5
    assert t.v_mps[in_slow].max() <= 0.3 + 1e-9 and t.v_mps[in_slow].max() > 0.25
    assert t.v_mps[in_half].max() <= 0.2 + 1e-9  # 20 % of the base's 1 m/s
    assert t.v_mps[outside].max() > 0.45  # it drives faster outside the zones
    free = _run(controller, None)
    assert np.all(np.isinf(free.speed_cap_m_s)) and free.time_s < res.time_s


def test_a_run_without_zones_records_no_cap() -> None:
    res = _run("pure-pursuit" if "pure-pursuit" in CONTROLLERS else next(iter(CONTROLLERS)), None)
    assert res.speed_cap_m_s.shape == (len(res.trace),) and res.speed_over_cap_m_s == 0.0
    assert math.isinf(float(res.speed_cap_m_s[0]))
