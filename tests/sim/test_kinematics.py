"""Differential-drive kinematics: limits, midpoint integration, wrapping, bad input."""

from __future__ import annotations

import math

import pytest
from hypothesis import given
from hypothesis import strategies as st

from clearnav.errors import ParameterError
from clearnav.sim import DiffDriveLimits, RobotState, VelocityCommand, step, wrap_angle

FAST = DiffDriveLimits(max_speed_mps=2.0, max_omega_radps=3.0, max_accel_mps2=1e3,
                       max_alpha_radps2=1e3)  # fmt: skip
angles = st.floats(-math.pi, math.pi)
coords = st.floats(-50.0, 50.0)


@given(coords, coords, angles)
def test_zero_command_from_rest_keeps_the_pose(x: float, y: float, yaw: float) -> None:
    s = RobotState(x_m=x, y_m=y, yaw_rad=yaw)
    out = step(s, VelocityCommand(0.0, 0.0), 0.05, DiffDriveLimits())
    assert (out.x_m, out.y_m, out.v_mps, out.omega_radps) == (x, y, 0.0, 0.0)
    assert out.yaw_rad == pytest.approx(wrap_angle(yaw), abs=1e-15)


@given(coords, coords, angles, st.floats(-3.0, 3.0))
def test_pure_rotation_keeps_the_position(x: float, y: float, yaw: float, w: float) -> None:
    s = RobotState(x_m=x, y_m=y, yaw_rad=yaw)
    for _ in range(20):
        s = step(s, VelocityCommand(0.0, w), 0.05, FAST)
    assert (s.x_m, s.y_m) == (x, y)
    assert math.cos(s.yaw_rad - (yaw + w)) == pytest.approx(1.0, abs=1e-9)  # 20·0.05 s = 1 s


@given(st.floats(0.0, 2.0), angles, st.integers(1, 200))
def test_straight_run_moves_v_times_t(v: float, yaw: float, n: int) -> None:
    s = RobotState(x_m=0.0, y_m=0.0, yaw_rad=yaw, v_mps=v)
    for _ in range(n):
        s = step(s, VelocityCommand(v, 0.0), 0.05, FAST)
    assert math.hypot(s.x_m, s.y_m) == pytest.approx(v * n * 0.05, rel=1e-9, abs=1e-12)
    if v > 1e-6:
        assert math.cos(math.atan2(s.y_m, s.x_m) - yaw) == pytest.approx(1.0, abs=1e-9)


@pytest.mark.parametrize(("v", "w", "dt"), [(0.5, 1.0, 0.05), (1.0, -2.0, 0.05), (0.3, 0.5, 0.2)])
def test_constant_arc_lands_on_the_midpoint_circle(v: float, w: float, dt: float) -> None:
    """Midpoint integration is exact in heading, and each step is a chord of length v·dt.

    So the poses lie exactly on a circle of radius R' = v·dt / (2 sin(ω·dt/2)), not
    R = v/ω: R'/R = (ω·dt/2)/sin(ω·dt/2) ≈ 1 + (ω·dt)²/24. Both facts are asserted.
    """
    s = RobotState(x_m=1.0, y_m=2.0, yaw_rad=0.3, v_mps=v, omega_radps=w)
    r = v / w
    r_mid = v * dt / (2.0 * math.sin(w * dt / 2.0))
    nx, ny = -math.sin(0.3), math.cos(0.3)  # left normal at the start
    cx, cy = 1.0 + r * nx, 2.0 + r * ny
    cmx, cmy = 1.0 + r_mid * nx, 2.0 + r_mid * ny
    for k in range(1, 101):
        s = step(s, VelocityCommand(v, w), dt, FAST)
        assert math.hypot(s.x_m - cmx, s.y_m - cmy) == pytest.approx(abs(r_mid), rel=1e-9)
        theta = 0.3 + w * dt * k
        ax = cx + r * math.sin(theta)
        ay = cy - r * math.cos(theta)
        # Position error against the analytic circle: at most 2·|R' − R| + rounding.
        assert math.hypot(s.x_m - ax, s.y_m - ay) <= 2 * abs(r_mid - r) + 1e-9
        assert math.cos(s.yaw_rad - theta) == pytest.approx(1.0, abs=1e-12)
    assert abs(r_mid / r - 1.0) == pytest.approx((w * dt) ** 2 / 24, rel=0.01)


@given(
    st.floats(-2.0, 2.0), st.floats(-5.0, 5.0), st.floats(-10.0, 10.0), st.floats(-10.0, 10.0),
    st.floats(0.001, 0.5),
)  # fmt: skip
def test_acceleration_and_speed_limits_hold(v0: float, w0: float, vc: float, wc: float,
                                            dt: float) -> None:  # fmt: skip
    lim = DiffDriveLimits(max_speed_mps=1.0, max_reverse_speed_mps=0.5, max_omega_radps=2.0,
                          max_accel_mps2=2.0, max_alpha_radps2=4.0)  # fmt: skip
    v0 = min(max(v0, -0.5), 1.0)
    w0 = min(max(w0, -2.0), 2.0)
    s = step(RobotState(x_m=0.0, y_m=0.0, yaw_rad=0.0, v_mps=v0, omega_radps=w0),
             VelocityCommand(vc, wc), dt, lim)  # fmt: skip
    assert abs(s.v_mps - v0) <= 2.0 * dt + 1e-12
    assert abs(s.omega_radps - w0) <= 4.0 * dt + 1e-12
    assert -0.5 <= s.v_mps <= 1.0 and -2.0 <= s.omega_radps <= 2.0
    assert -math.pi < s.yaw_rad <= math.pi


def test_no_reversing_by_default() -> None:
    s = step(RobotState(x_m=0.0, y_m=0.0, yaw_rad=0.0), VelocityCommand(-1.0, 0.0), 0.1,
             DiffDriveLimits())  # fmt: skip
    assert s.v_mps == 0.0 and s.x_m == 0.0


@given(st.floats(-100.0, 100.0))
def test_wrap_angle_range(a: float) -> None:
    w = wrap_angle(a)
    assert -math.pi < w <= math.pi
    assert math.cos(w - a) == pytest.approx(1.0, abs=1e-9)


@pytest.mark.parametrize("dt", [0.0, -0.05, math.nan, math.inf])
def test_bad_dt_raises(dt: float) -> None:
    with pytest.raises(ParameterError, match="dt_s"):
        step(RobotState(x_m=0.0, y_m=0.0, yaw_rad=0.0), VelocityCommand(0.0, 0.0), dt,
             DiffDriveLimits())  # fmt: skip


@pytest.mark.parametrize(
    ("field", "value"),
    [("max_speed_mps", 0.0), ("max_speed_mps", -1.0), ("max_omega_radps", math.nan),
     ("max_accel_mps2", 0.0), ("max_alpha_radps2", -4.0), ("max_reverse_speed_mps", -0.1)],
)  # fmt: skip
def test_bad_limits_raise_naming_the_field(field: str, value: float) -> None:
    with pytest.raises(ParameterError, match=field):
        DiffDriveLimits(**{field: value})
