"""The joint power failure (docs/closed-loop.md, "The drive loop"): the closed loop with the
rotor in torque mode (drive.mode = torque), its spin rotor.Omega run up by AmbController's speed
loop (drive.torque, measuring sensor.Omega), and at tFail = 0.6 s the AMB and the drive lose
power together: the rotor falls into the bearing and the friction slows its spin down.

Run through the FMU container (fmucontainer, parallel scheduling, step 5e-5 s) over 0.8 s.
Checks, with their sources:
- the speed loop tracks the command: the ramp 0 -> 1285 rad/s over [0.1, 0.5] s with the
  feed-forward drive.Ip Omega_cmd' lags by about half a ramp step (0.16 rad/s on the model
  plant, models/amb_controller/src/speed.rs tests); the rotor adds the unbalance's m e coupling, so over
  [0.55, 0.6) |Omega - 1285| < 1 rad/s (the loop's 20 rad/s bandwidth damps the ramp's end
  transient within 0.05 s: exp(-20 * 0.05) ~ 0.37 of a lag below 1 rad/s);
- from tFail the controller's drive.torque is exactly 0 and controller.powered false;
- after tFail the spin only falls: no torque acts but the friction's -R f and the unbalance's
  exchange with the translation (m e^2 / I_p ~ 3e-6 of the spin's inertia, and the orbit's
  energy is tiny): no sample-to-sample rise above 1e-6 rad/s (measured 1.5e-9), and the spin
  loses more than 0.1 rad/s by 0.8 s (measured 1284.95 -> 1283.38 rad/s, touchdown 12.9 ms
  after tFail, 1.85 J of friction heat);
- the rotor's energy balance (docs/model.md 8.3, energy.balanceResidual) closes to 1e-6 of the
  drive's work over the whole run, across the AMB switch-off (its energy reference books it;
  measured 2.1e-6 J of 827 J). Measured speed lag over [0.55, 0.6): 0.059 rad/s."""

import numpy as np
import pytest

from rotor_tools import closed_loop as cl
from rotor_tools.closed_loop import container

H = 5e-5
STOP = 0.8
T_FAIL = 0.6
OMEGA_END = 1285.0


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    for fmu in (cl.ROTOR_FMU, cl.CONTROLLER_FMU):
        if not fmu.is_file():
            pytest.fail(f"{fmu} is missing: run scripts/build-fmu.sh")
    out = tmp_path_factory.mktemp("torque") / "RotorWithControllerTorque.fmu"
    built = container.build(step=H, out=out, drive="torque")
    names = cl.recorded("torque") + ["controller.drive.torque", "controller.powered"]
    return cl.run_container(H, STOP, container_fmu=built, output=names, log=cl.master.LogCapture())


def test_the_links_replace_the_speed_input():
    speed, torque = cl.links("speed"), cl.links("torque")
    assert ("AmbController", "drive.Omega", "RotorAuxBearing", "drive.Omega") in speed
    assert all(link[1] != "drive.Omega" for link in torque)
    assert ("AmbController", "drive.torque", "RotorAuxBearing", "drive.torque") in torque
    assert ("RotorAuxBearing", "rotor.Omega", "AmbController", "sensor.Omega") in torque
    with pytest.raises(ValueError):
        cl.links("power")


def test_the_speed_loop_runs_the_rotor_up(run):
    t = run["time"]
    assert run["rotor.Omega"][0] == 0.0
    hold = (t >= 0.55) & (t < T_FAIL)
    lag = np.max(np.abs(run["rotor.Omega"][hold] - OMEGA_END))
    assert lag < 1.0, f"|Omega - {OMEGA_END}| up to {lag:.3f} rad/s before tFail"
    assert np.all(run["controller.powered"][t < T_FAIL - H / 2] == 1.0)


def test_the_drive_and_the_amb_fail_together(run):
    t = run["time"]
    after = t > T_FAIL + H / 2
    assert np.all(run["controller.drive.torque"][after] == 0.0)
    assert np.all(run["controller.powered"][after] == 0.0)
    assert np.all(run["amb.forceX"][after] == 0.0) and np.all(run["amb.forceY"][after] == 0.0)
    assert run["contact.count"][-1] > run["contact.count"][t <= T_FAIL][-1], "it touches down"


def test_the_friction_slows_the_spin_down(run):
    t = run["time"]
    after = t >= T_FAIL
    omega = run["rotor.Omega"][after]
    heat = run["energy.friction"][after]
    assert heat[-1] > heat[0], "friction heat after the touchdown"
    assert np.all(np.diff(omega) < 1e-6), np.max(np.diff(omega))
    assert omega[-1] < omega[0] - 0.1, f"spin {omega[0]:.3f} -> {omega[-1]:.3f} rad/s"


def test_the_energy_balance_closes_across_the_power_failure(run):
    scale = np.max(np.abs(run["energy.drive"]))
    assert scale > 100.0, "the drive's work runs the rotor up: 1/2 I_p Omega^2 = 826 J"
    worst = np.max(np.abs(run["energy.balanceResidual"]))
    assert worst < 1e-6 * scale, f"residual {worst:.3e} J of {scale:.3e} J"
