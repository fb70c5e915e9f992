"""The recorded trace of a simulated run, shared by the simulator and the recorders."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from clearnav.robot.state import RobotState

__all__ = ["SimTrace"]


def _column(name: str, values: NDArray[np.float64] | NDArray[np.bool_], n: int) -> None:
    if values.shape[:1] != (n,):
        raise ValueError(f"{name} must have {n} rows, got shape {values.shape}")


@dataclass(frozen=True, eq=False)
class SimTrace:
    """Everything recorded at each simulation step k = 0..N-1 (k = 0 is the start).

    Attributes
    ----------
    t_s : (N,) float64
        Simulation time, seconds from 0.
    x_m, y_m, yaw_rad, v_mps, omega_radps : (N,) float64
        State after step k (k = 0: the initial state).
    cmd_v_mps, cmd_omega_radps : (N,) float64
        Command issued at step k (applied during step k → k+1); 0 at the last row.
    contact : (N,) bool
        True when the footprint touched an obstacle (or left the map) at step k.
    lookahead_m : (N, 2) float64
        The controller's target point at step k, NaN where it has none.
    path_world_m : (M, 2) float64
        The planned path being followed, metres.
    dt_s : float
        Step length, seconds.
    """

    t_s: NDArray[np.float64]
    x_m: NDArray[np.float64]
    y_m: NDArray[np.float64]
    yaw_rad: NDArray[np.float64]
    v_mps: NDArray[np.float64]
    omega_radps: NDArray[np.float64]
    cmd_v_mps: NDArray[np.float64]
    cmd_omega_radps: NDArray[np.float64]
    contact: NDArray[np.bool_]
    lookahead_m: NDArray[np.float64]
    path_world_m: NDArray[np.float64]
    dt_s: float

    def __post_init__(self) -> None:
        n = self.t_s.shape[0]
        for name in ("x_m", "y_m", "yaw_rad", "v_mps", "omega_radps", "cmd_v_mps",
                     "cmd_omega_radps", "contact", "lookahead_m"):  # fmt: skip
            _column(name, getattr(self, name), n)
        if not (math.isfinite(self.dt_s) and self.dt_s > 0):
            raise ValueError(f"dt_s must be > 0, got {self.dt_s!r}")

    def __len__(self) -> int:
        return int(self.t_s.shape[0])

    def state(self, k: int) -> RobotState:
        """The state at step ``k``."""
        return RobotState(
            x_m=float(self.x_m[k]),
            y_m=float(self.y_m[k]),
            yaw_rad=float(self.yaw_rad[k]),
            v_mps=float(self.v_mps[k]),
            omega_radps=float(self.omega_radps[k]),
        )
