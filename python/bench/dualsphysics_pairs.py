"""Side-by-side timing of oilsph and DualSPHysics on the 2D dam break (docs/performance.md).

Runs the two codes in pairs, A B A B, on the same machine, and prints every wall time and
the medians. oilsph runs `oilsph --threads N bench cases/dam_break_2d.toml --end-time 0.1`
(the release build of this checkout unless OILSPH_BIN is set). DualSPHysics is not ours
to ship: point the environment at a build of it.

    DUALSPHYSICS_BIN   the DualSPHysics CPU executable (e.g. DualSPHysics5.4CPU_linux64)
    DUALSPHYSICS_CASE  the case made by GenCase from CaseDambreakVal2D_Def.xml with the
                       settings of docs/performance.md (dp 0.01, Verlet, Wendland,
                       alpha 0.02, Fourtakas delta 0.1, one layer of dynamic boundaries):
                       the path without extension, e.g. CaseDambreakVal2D_out/CaseDambreakVal2D
    DUALSPHYSICS_ARGS  extra arguments (default "-sv:none -svres:0 -tmax:0.1"), to which
                       "-ompthreads:N" is added

Without DUALSPHYSICS_BIN only oilsph runs. Usage:

    python python/bench/dualsphysics_pairs.py [--threads 1 2] [--pairs 3]

Check that nothing else runs on the machine (the script prints the load average before
each pair); a loaded machine shows in the spread of the pairs.
"""

import argparse
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]


def timed(cmd, cwd=None):
    start = time.perf_counter()
    done = subprocess.run(cmd, cwd=cwd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    wall = time.perf_counter() - start
    if done.returncode != 0:
        sys.exit(f"{cmd[0]} failed ({done.returncode}):\n{done.stdout[-2000:]}")
    return wall, done.stdout


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--threads", type=int, nargs="+", default=[1, 2])
    ap.add_argument("--pairs", type=int, default=3)
    args = ap.parse_args()

    oilsph = os.environ.get("OILSPH_BIN", str(ROOT / "target" / "release" / "oilsph"))
    if not Path(oilsph).exists():
        sys.exit(f"{oilsph} not found: run `cargo build --release` first or set OILSPH_BIN")
    dsph = os.environ.get("DUALSPHYSICS_BIN")
    dcase = os.environ.get("DUALSPHYSICS_CASE")
    dargs = os.environ.get("DUALSPHYSICS_ARGS", "-sv:none -svres:0 -tmax:0.1").split()
    if dsph and not dcase:
        sys.exit("DUALSPHYSICS_BIN is set but DUALSPHYSICS_CASE is not")
    if not dsph:
        print("DUALSPHYSICS_BIN not set: timing oilsph only")

    case = str(ROOT / "cases" / "dam_break_2d.toml")
    for threads in args.threads:
        times = {"oilsph": [], "DualSPHysics": []}
        for k in range(args.pairs):
            print(f"threads {threads}, pair {k + 1}: load average {os.getloadavg()[0]:.2f}")
            wall, _ = timed([oilsph, "--threads", str(threads), "bench", case, "--end-time", "0.1"])
            times["oilsph"].append(wall)
            print(f"  oilsph        {wall:7.2f} s")
            if dsph:
                out = tempfile.mkdtemp(prefix="dsph_")
                try:
                    wall, _ = timed([dsph, dcase, out, *dargs, f"-ompthreads:{threads}"])
                finally:
                    shutil.rmtree(out, ignore_errors=True)
                times["DualSPHysics"].append(wall)
                print(f"  DualSPHysics  {wall:7.2f} s")
        med = {name: statistics.median(t) for name, t in times.items() if t}
        line = ", ".join(f"{name} median {m:.2f} s" for name, m in med.items())
        if len(med) == 2:
            line += f"; oilsph faster by {med['DualSPHysics'] / med['oilsph']:.2f}x"
        print(f"threads {threads}: {line}")


if __name__ == "__main__":
    main()
