"""auto-tf on ch2 over Python against `vistf auto-tf`, in the same run (issue 34's goal: at most
5% longer). Each round runs, alternately, a fresh `build/vistf auto-tf` process and a fresh
Python process that imports vistf, reads the volume, runs auto_tf and saves the TF and its three
pictures: the same work as the command line's, from its start to its last file. The calls' own time (read to save) is
measured inside each too: the CLI's report stages, Python's clock.

usage: PYTHONPATH=build/python /usr/bin/python3 bench/python_overhead.py [--rounds N] [--build build]
"""
import argparse
import json
import pathlib
import statistics
import subprocess
import sys
import tempfile
import time

CH2 = "/usr/share/mricron/templates/ch2.nii.gz"
PYTHON_RUN = """
import sys, time, json
t0 = time.perf_counter()
import vistf
t1 = time.perf_counter()
v = vistf.read_volume(sys.argv[1])
r = vistf.auto_tf(v)
r.tf.save(sys.argv[2])
for name, image in r.diagnostics().items():  # the pictures the CLI writes beside its TF
    vistf.write_png(sys.argv[2].replace(".json", f"_{name}.png"), image)
t2 = time.perf_counter()
print(json.dumps({"import": t1 - t0, "call": t2 - t1}))
"""


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--rounds", type=int, default=7)
    p.add_argument("--build", default="build")
    a = p.parse_args()
    cli = pathlib.Path(a.build) / "vistf"
    cli_wall, cli_call, py_wall, py_call, py_import = [], [], [], [], []
    with tempfile.TemporaryDirectory() as tmp:
        tmp = pathlib.Path(tmp)
        for _ in range(a.rounds):
            t = time.perf_counter()
            subprocess.run([cli, "--quiet", "auto-tf", CH2, "-o", tmp / "cli.json", "--report", tmp / "report.json"], check=True)
            cli_wall.append(time.perf_counter() - t)
            cli_call.append(json.loads((tmp / "report.json").read_text())["timings_s"]["total"])
            t = time.perf_counter()
            out = subprocess.run([sys.executable, "-c", PYTHON_RUN, CH2, tmp / "py.json"], check=True, capture_output=True, text=True).stdout
            py_wall.append(time.perf_counter() - t)
            inner = json.loads(out)
            py_call.append(inner["call"])
            py_import.append(inner["import"])
        same = (tmp / "cli.json").read_bytes() == (tmp / "py.json").read_bytes()
    med = statistics.median
    print(f"rounds: {a.rounds}; TF files identical: {same}")
    print("| measure | `vistf auto-tf` | Python | Python / CLI |\n|---|---|---|---|")
    print(f"| process start to TF written (median) | {med(cli_wall):.2f} s | {med(py_wall):.2f} s | {med(py_wall) / med(cli_wall):.3f} |")
    print(f"| read + auto-tf + save inside the process (median) | {med(cli_call):.2f} s | {med(py_call):.2f} s | {med(py_call) / med(cli_call):.3f} |")
    print(f"| import vistf (median) | | {med(py_import) * 1000:.0f} ms | |")


if __name__ == "__main__":
    main()
