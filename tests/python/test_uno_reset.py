"""Issue 35.5: the Uno resets when its port opens (DTR), and the rig's stand-ins imitate it:
a boot of about 1-2 s after an open with DTR down, during which bytes are lost. RigAdapter
handles it: HELLO is retried until hello_timeout, and the port is opened with HUPCL cleared,
so closing it keeps DTR up and only the first open of a sitting resets the board."""

import os
import subprocess
import time

from test_hardware_day import RIG_SETTINGS, Rig, rig_completed, run_cmd


def resets(lines):
    return [l for l in lines if "the board resets" in l]


def test_every_open_resets_the_board_as_a_stock_ttyacm_does(tmp_path):
    emu = Rig("emulator", tmp_path)
    try:
        for _ in range(2):
            fd = os.open(emu.port, os.O_RDWR | os.O_NOCTTY)
            time.sleep(0.2)
            os.close(fd)
            time.sleep(0.2)
        lines = emu.lines()
    finally:
        emu.close()
    assert len(resets(lines)) == 2, lines
    assert sum("host close" in l for l in lines) == 2


def test_a_sitting_of_several_runs_resets_the_board_once(tmp_path):
    emu = Rig("emulator", tmp_path, duration=300)
    try:
        r = subprocess.run(run_cmd(emu.port, tmp_path / "out", "--scenario", "A", "--controller", "both",
                                   "--duration", "2"), capture_output=True, text=True, timeout=240)
        lines = emu.lines()
    finally:
        emu.close()
    assert rig_completed(r), r.stderr
    # One reset, at the first open: RigAdapter keeps the port open from the first run through
    # the rest monitor to the second run (no close, no new open).
    assert len(resets(lines)) == 1, resets(lines)
    closes = [int(l.split()[0]) for l in lines if "host close" in l]
    last_cmd = max(int(l.split()[0]) for l in lines if " host cmd " in l)
    assert len(closes) <= 1 and all(c > last_cmd for c in closes), "the port stayed open across the sitting"
    # Bytes sent during the boot are lost: the first HELLOs go unanswered, later ones are.
    boot_end = next(int(l.split()[0]) for l in lines if l.endswith(" boot"))
    hellos = [int(l.split()[0]) for l in lines if " host hello " in l]
    assert hellos and hellos[0] < boot_end, "HELLO was sent during the boot and retried after it"


def test_the_firmware_in_simavr_boots_after_the_open_and_the_run_completes(tmp_path):
    sim = Rig("rig-sim", tmp_path)
    try:
        r = subprocess.run(run_cmd(sim.port, tmp_path / "out", "--scenario", "A", "--controller", "lqi",
                                   "--duration", "2"), capture_output=True, text=True, timeout=120)
        lines = sim.lines()
    finally:
        sim.close()
    assert rig_completed(r), r.stderr
    assert len(resets(lines)) == 1, [l for l in lines if "host" in l and "open" in l]
