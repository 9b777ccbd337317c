"""The torque-scale observer (`controllers.torque_observer`) on a 1-DOF plant whose motor delivers s
times its command, against the closed form of its first-order approach."""

from __future__ import annotations

import numpy as np
import pytest

from controllers.torque_observer import TorqueScaleObserver, scale_command, update_torque_scale

PERIOD_S = 0.001
SUBSTEPS = 10
INERTIA_KGM2 = 0.05
LOAD_NM = 20.0
"""The constant torque the joint must hold (a leg's share of the weight), planned exactly."""
OMEGA_RAD_S, ZETA = 45.0, 0.4
"""The compliant gains' rule (docs/balance.md)."""
TIME_CONSTANT_S = 0.5


def _run(scale: float, seconds: float, limit_Nm: float = 1e6) -> tuple[np.ndarray, np.ndarray, float]:
    """θ = 1/ŝ per period, the command sent, and the largest |q̇| [rad/s], of the plant
    I q̈ = s · clip(θ (τ_ff + kp (0 − q) − kd q̇)) − τ_load, starting at rest on its target."""
    observer = TorqueScaleObserver(TIME_CONSTANT_S, (0.5, 1.5), 0.02, PERIOD_S)
    kp = np.array([INERTIA_KGM2 * OMEGA_RAD_S**2])
    kd = np.array([2 * ZETA * INERTIA_KGM2 * OMEGA_RAD_S])
    limit = np.array([limit_Nm])
    zero = np.zeros(1)
    q = qd = 0.0
    fastest = 0.0
    thetas, commands = [], []
    for _ in range(round(seconds / PERIOD_S)):
        feedforward = np.array([LOAD_NM])
        estimate = update_torque_scale(
            observer.block,
            np.array([0.0]),
            kp,
            kd,
            limit,
            zero,
            zero,
            np.array([q]),
            np.array([qd]),
            feedforward,
            0.0,  # no DCM error: the robot follows its plan
        )
        theta = 1.0 / estimate
        gains_kp, gains_kd = np.zeros(1), np.zeros(1)
        scale_command(theta, kp, kd, gains_kp, gains_kd, feedforward)
        command = float(
            np.clip(feedforward[0] + gains_kp[0] * (0 - q) + gains_kd[0] * (0 - qd), -limit_Nm, limit_Nm)
        )
        for _ in range(SUBSTEPS):  # the command held over the period (semi-implicit Euler)
            qd += (scale * command - LOAD_NM) / INERTIA_KGM2 * PERIOD_S / SUBSTEPS
            q += qd * PERIOD_S / SUBSTEPS
        fastest = max(fastest, abs(qd))
        thetas.append(theta)
        commands.append(command)
    return np.array(thetas), np.array(commands), fastest


@pytest.mark.parametrize("scale", [0.7, 0.85, 1.2])
def test_the_command_gain_approaches_one_over_the_scale_with_the_time_constant(scale: float) -> None:
    seconds = 6 * TIME_CONSTANT_S
    thetas, _, fastest = _run(scale, seconds)
    beta = PERIOD_S / TIME_CONSTANT_S
    n = np.arange(1, thetas.size + 1)
    # quasi-static (s c = τ_ff once the PD has made up the difference): the filtered Σ τ_ff c
    # approaches τ_ff²/s from its prior τ_ff² as (1 − β)^n; θ is its ratio to τ_ff² (one period late)
    closed = 1 / scale + (1 - 1 / scale) * (1 - beta) ** (n - 1)
    # what the quasi-static model leaves out: s c − τ_load = I q̈, which the filter integrates by
    # parts to at most 2 I max|q̇| / (s T) in Σ τ_ff c, relative to τ_ff²
    bound = 2 * INERTIA_KGM2 * fastest / (scale * TIME_CONSTANT_S * LOAD_NM)
    assert bound < 0.1 * abs(1 - 1 / scale)  # the bound says something about the approach
    assert np.max(np.abs(thetas - closed)) <= bound
    assert abs(thetas[-1] - 1 / scale) <= bound + abs(1 - 1 / scale) * (1 - beta) ** (thetas.size - 1)


def test_the_estimate_does_not_wind_up_on_a_saturated_motor() -> None:
    # the motor cannot hold the load (s × limit < τ_load): the estimate stays in its range, and the
    # commands never exceed the limit that the observer accounts for
    limit = 0.9 * LOAD_NM / 0.7
    thetas, commands, _ = _run(0.7, 8 * TIME_CONSTANT_S, limit_Nm=limit)
    assert np.all((1 / thetas >= 0.5) & (1 / thetas <= 1.5))
    assert np.max(np.abs(commands)) <= limit
    # the clipped command enters the estimate: ŝ = τ_ff / limit once saturated, not the fall's rate
    assert 1 / thetas[-1] == pytest.approx(max(0.5, LOAD_NM / limit), rel=1e-3)
