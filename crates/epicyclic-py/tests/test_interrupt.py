"""Ctrl-C (SIGINT) stops a long `sweep` or `simulate` promptly with KeyboardInterrupt."""

import signal
import subprocess
import sys
import time

import pytest

from conftest import ROOT

CALLS = {
    # 100 000 exact points: a minute or more of work
    "sweep": 'epicyclic.sweep("paper", {"stage1.drive_pressure_angle_deg": "20:34:50", '
    '"errors.ring.eccentricity_um": "0:40:50", "errors.sun.eccentricity_um": "0:40:40"}, threads=1)',
    # HHT-α over 20 s at Δt = 1e-5 s: two million steps
    "simulate": 'epicyclic.simulate("paper", method="hht", dt_s=1e-5, t_end_s=20.0)',
    # 10⁷ tolerance samples on one thread: tens of seconds
    "monte_carlo": f'epicyclic.monte_carlo("paper", {str(ROOT / "examples" / "tolerances-class5.toml")!r}, '
    "samples=10_000_000, threads=1, records=False)",
}


@pytest.mark.parametrize("call", sorted(CALLS))
def test_ctrl_c_interrupts_a_long_call(call):
    script = f"import epicyclic, sys\nprint('started', flush=True)\n{CALLS[call]}\nprint('finished')\n"
    proc = subprocess.Popen([sys.executable, "-c", script], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        assert proc.stdout.readline().strip() == "started"
        time.sleep(1.0)  # well inside the call
        sent = time.monotonic()
        proc.send_signal(signal.SIGINT)
        out, err = proc.communicate(timeout=30)
        waited = time.monotonic() - sent
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
    assert "finished" not in out
    assert "KeyboardInterrupt" in err, err
    # the call checks for signals every 0.1 s; 5 s leaves room for a loaded machine
    assert waited < 5.0, waited
