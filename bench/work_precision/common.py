"""Shared helpers of the benchmark scripts: run one driver, time it, flatten its summary.

Plain Python 3 (stdlib only). The drivers must be built first (`./mlsale build`).
"""
import json
import os
import resource
import subprocess
import sys
import time

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
BIN = os.path.join(ROOT, "build", "bin")
THREADS = "1"
ENV = dict(os.environ, OMP_NUM_THREADS=THREADS, OMP_WAIT_POLICY="PASSIVE")


def need_build(drivers):
    missing = [d for d in drivers if not os.access(os.path.join(BIN, d), os.X_OK)]
    if missing:
        sys.exit("missing %s in %s: run ./mlsale build first" % (", ".join(missing), BIN))


def command(driver, sets, extra=()):
    cmd = [os.path.join(BIN, driver), "--summary-json"]
    for k, v in sets.items():
        cmd += ["--set", "%s=%s" % (k, v)]
    return cmd + list(extra)


def shell_line(driver, sets, extra=()):
    """The command as a user would type it from the repository root."""
    return " ".join(["build/bin/" + driver, "--summary-json"] +
                    ["--set %s=%s" % kv for kv in sets.items()] + list(extra))


def run(driver, sets, extra=(), timeout=None):
    """Runs one driver; returns (summary dict or None, rc, cpu seconds, wall seconds, stderr)."""
    r0 = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.time()
    try:
        p = subprocess.run(command(driver, sets, extra), capture_output=True, text=True, env=ENV,
                           timeout=timeout, cwd=ROOT)
        rc, out, err = p.returncode, p.stdout, p.stderr
    except subprocess.TimeoutExpired as e:
        rc, out, err = "timeout", "", (e.stderr or b"").decode(errors="replace")
    wall = time.time() - t0
    r1 = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (r1.ru_utime + r1.ru_stime) - (r0.ru_utime + r0.ru_stime)
    summary = None
    for line in reversed(out.strip().splitlines()):
        if line.startswith("{"):
            try:
                summary = json.loads(line)
            except ValueError:
                pass
            break
    return summary, rc, cpu, wall, err


def last_error_line(stderr):
    lines = [l for l in stderr.strip().splitlines() if ": error: " in l]
    return lines[-1] if lines else (stderr.strip().splitlines() or [""])[-1]


def write_csv(path, rows, columns):
    import csv
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=columns, extrasaction="ignore")
        w.writeheader()
        for r in rows:
            w.writerow(r)


def fmt(x, spec=".3g"):
    if x is None or x == "":
        return "-"
    if isinstance(x, float):
        return format(x, spec)
    return str(x)
