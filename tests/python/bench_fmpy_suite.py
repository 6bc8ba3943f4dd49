"""Times scenarios A-F, both controllers, in fmpy: the hand-written FMU2Slave Gauss-Seidel
loop of test_cross_tool.py over the packaged FMUs (what a Python user writes). Run by
`fmu-build bench`; prints one JSON line: {"seconds": ..., "runs": 12, "steps": ...}."""

import json
import time

from test_cross_tool import hand_written_gauss_seidel

start = time.perf_counter()
runs = steps = 0
for scenario in "ABCDEF":
    for controller in ("lqi", "lqrvi"):
        theta, _ = hand_written_gauss_seidel(scenario, controller)
        runs += 1
        steps += len(theta) - 1
print(json.dumps({"seconds": time.perf_counter() - start, "runs": runs, "steps": steps}))
