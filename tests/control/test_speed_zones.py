"""The speed-zone limiter: a command scaled under the cap at the robot's position, its arc kept."""

from __future__ import annotations

import math

import pytest
from hypothesis import given
from hypothesis import strategies as st

from clearnav.control.speed_zones import ZoneSpeedLimit, cap_command
from clearnav.errors import ParameterError
from clearnav.grid import SpeedZone, Zones
from clearnav.robot.state import VelocityCommand


@given(st.floats(-2, 2), st.floats(-3, 3), st.floats(0.01, 3))
def test_the_capped_command_keeps_the_cap_and_the_curvature(v: float, w: float, cap: float) -> None:
    out = cap_command(VelocityCommand(v, w), cap)
    assert abs(out.v_mps) <= cap + 1e-12
    if abs(v) <= cap:
        assert out == VelocityCommand(v, w)
    else:
        assert out.omega_radps * v == pytest.approx(w * out.v_mps, abs=1e-12)  # same ω / v


def test_the_limit_reads_the_cap_at_the_position() -> None:
    zones = Zones(speed=(SpeedZone([[0, 0], [1, 0], [1, 1], [0, 1]], speed_percent=25),))
    limit = ZoneSpeedLimit(zones, 0.8)
    assert limit.active and limit.cap_at(0.5, 0.5) == pytest.approx(0.2)
    assert math.isinf(limit.cap_at(2.0, 2.0))
    assert limit.limit(VelocityCommand(0.5, 0.5), 0.5, 0.5).v_mps == pytest.approx(0.2)
    assert limit.limit(VelocityCommand(0.5, 0.5), 2.0, 2.0) == VelocityCommand(0.5, 0.5)
    assert not ZoneSpeedLimit(None, 1.0).active
    with pytest.raises(ParameterError, match="cap_m_s"):
        cap_command(VelocityCommand(0.1, 0.0), 0.0)
