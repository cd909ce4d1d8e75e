#!/usr/bin/python3
"""Crashes, many of them (issue 10): SIGKILL a run at moments drawn from a seed, resume it,
and again, N times in a row; then finish it and compare it with the run that was never
interrupted: the final state hash, every checkpoint (its name, its logged hash, and every
dataset and attribute but /events, the log it carries, which has the `resumed` events), every
frame segment byte for byte, final_state.csv, and the log's hash chain.

The kill moments are timed by the run's own progress, not by clocks tuned to one machine:
  - `event`: after the k-th new line of events.jsonl (k = 1..4), then a further random
    fraction of the time the run took between its last two events;
  - `write`: inside a write, at the n-th passage (n = 1..3) of one of io/fault_point.hpp's
    named moments, where the test-only binary `shearcell_faults` pauses (SHEARCELL_FAULT).
The reference run uses the shipped `shearcell`; the killed one `shearcell_faults`.

usage: kill_stress.py SHEARCELL SHEARCELL_FAULTS PLUGIN_DIR CONFIG [--kills N] [--seed S]
                      [--until T] [--keep DIR] [--replay]
Prints the tally: kills, kills that hit a live run, kills inside a write (per moment),
resumes, restarts (killed before the first checkpoint), mismatches (must be 0). Exit 0
when every comparison holds and every kill hit a live run.
"""
import argparse
import glob
import json
import os
import random
import shutil
import signal
import subprocess
import sys
import tempfile
import time

import numpy as np

FAULT_POINTS = ["checkpoint.half_written", "checkpoint.unlogged", "frame.half_appended",
                "segment.closed", "event.half_written", "event.unheaded", "file.tmp_written"]


def line_count(path):
    try:
        with open(path, "rb") as f:
            return f.read().count(b"\n")
    except FileNotFoundError:
        return 0


def run(*args):
    p = subprocess.run(list(args), capture_output=True, text=True)
    return p.returncode, p.stdout + p.stderr


class Tally:
    def __init__(self):
        self.kills = self.live = self.resumes = self.restarts = self.missed = 0
        self.inside = {}
        self.mismatches = []

    def report(self):
        inside = sum(self.inside.values())
        print(f"kills: {self.kills}, hit a live run: {self.live}, inside a write: {inside}, "
              f"resumes: {self.resumes}, restarts before the first checkpoint: {self.restarts}, "
              f"ended before the kill: {self.missed}, mismatches: {len(self.mismatches)}")
        for point in FAULT_POINTS:
            print(f"  inside {point}: {self.inside.get(point, 0)}")
        for m in self.mismatches:
            print("  MISMATCH " + m)


def kill_once(cmd, run_dir, marker, rng, tally):
    """Start cmd, kill it at one drawn moment, and say whether the run ended on its own."""
    env = dict(os.environ)
    log = os.path.join(run_dir, "events.jsonl")
    mode = rng.choice(["event", "write"])
    if mode == "write":
        point = rng.choice(FAULT_POINTS)
        env["SHEARCELL_FAULT"] = f"{point}:{rng.randint(1, 3)}"
        env["SHEARCELL_FAULT_MARKER"] = marker
    else:
        k = rng.randint(1, 4)
        fraction = rng.random()
    if os.path.exists(marker):
        os.remove(marker)
    start_lines = line_count(log)
    p = subprocess.Popen(cmd, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE,
                         text=True)
    times = []  # when each new event line was seen
    seen = start_lines
    while p.poll() is None:
        if mode == "write":
            if os.path.exists(marker):
                break
        else:
            n = line_count(log)
            while seen < n:
                times.append(time.monotonic())
                seen += 1
            if seen - start_lines >= k:
                gap = times[-1] - times[-2] if len(times) >= 2 else 0.0
                time.sleep(fraction * min(gap, 1.0))
                break
        time.sleep(0.001)
    alive = p.poll() is None
    if alive:
        p.send_signal(signal.SIGKILL)
    err = p.communicate()[1]
    tally.kills += 1
    if alive and p.returncode == -signal.SIGKILL:
        tally.live += 1
        if mode == "write":
            tally.inside[point] = tally.inside.get(point, 0) + 1
        return False, err
    tally.missed += 1
    return True, err


def compare(whole, crashed, h5py, tally):
    def bad(what):
        tally.mismatches.append(what)

    def names(d, pattern):
        return sorted(os.path.basename(p) for p in glob.glob(os.path.join(d, pattern)))

    for sub, pattern in [("checkpoints", "*.h5"), ("frames", "*.h5")]:
        a, b = names(os.path.join(whole, sub), pattern), names(os.path.join(crashed, sub), pattern)
        if a != b:
            bad(f"{sub}/: {len(a)} files in the whole run, {len(b)} in the killed one: "
                f"{sorted(set(a) ^ set(b))[:4]}")
    for name in names(os.path.join(whole, "frames"), "*.h5"):
        pa, pb = os.path.join(whole, "frames", name), os.path.join(crashed, "frames", name)
        if os.path.exists(pb) and open(pa, "rb").read() != open(pb, "rb").read():
            bad(f"frames/{name} differs")
    leftovers = [p for p in glob.glob(os.path.join(crashed, "*", "*"))
                 if p.endswith((".part", ".tmp", ".bad"))]
    if leftovers:
        bad(f"left over after the final resume: {leftovers[:4]}")

    def objects(f):
        out = {"/": f}
        f.visititems(lambda n, o: out.__setitem__("/" + n, o))
        return out

    for name in names(os.path.join(whole, "checkpoints"), "*.h5"):
        pb = os.path.join(crashed, "checkpoints", name)
        if not os.path.exists(pb):
            continue
        with h5py.File(os.path.join(whole, "checkpoints", name), "r") as fa, \
                h5py.File(pb, "r") as fb:
            oa, ob = objects(fa), objects(fb)
            if sorted(oa) != sorted(ob):
                bad(f"{name}: objects {sorted(set(oa) ^ set(ob))}")
                continue
            for path, a in oa.items():
                if path == "/events":  # the log up to this checkpoint: it has `resumed` lines
                    continue
                b = ob[path]
                if sorted(a.attrs) != sorted(b.attrs) or any(
                        np.asarray(a.attrs[k]).tobytes() != np.asarray(b.attrs[k]).tobytes()
                        for k in a.attrs):
                    bad(f"{name}: attributes of {path} differ")
                if isinstance(a, h5py.Dataset):
                    if a.dtype != b.dtype or a.shape != b.shape or a[()].tobytes() != b[()].tobytes():
                        bad(f"{name}: {path} differs")
    for f in ["final_state.csv"]:
        if open(os.path.join(whole, f), "rb").read() != open(os.path.join(crashed, f), "rb").read():
            bad(f + " differs")


def logged(run_dir, binary):
    """(checkpoint file -> state hash, final state hash) from `log --json`; its exit status."""
    code, out = run(binary, "log", run_dir, "--json")
    ckpts, final = {}, None
    for line in out.splitlines():
        if not line.startswith("{"):
            continue
        e = json.loads(line)
        if e["type"] == "checkpoint_written":
            ckpts[e["payload"]["file"]] = e["state_hash"]
        if e["type"] == "run_finished":
            final = e["state_hash"]
    return code, ckpts, final


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("shearcell")
    ap.add_argument("faults")
    ap.add_argument("plugin_dir")
    ap.add_argument("config")
    ap.add_argument("--kills", type=int, default=100)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--until", type=float, default=4.0)
    ap.add_argument("--keep", help="work in this directory and leave it")
    ap.add_argument("--replay", action="store_true", help="also `replay` the killed run")
    a = ap.parse_args()
    os.environ["HDF5_PLUGIN_PATH"] = a.plugin_dir
    import h5py

    tmp = a.keep or tempfile.mkdtemp(prefix="shearcell-kills-")
    os.makedirs(tmp, exist_ok=True)
    rng = random.Random(a.seed)
    tally = Tally()
    # Frequent checkpoints and frames, so that writes are many and each life moves the run on.
    sets = ["--threads", "1", "--set", f"shear.until={a.until}", "--set",
            "output.checkpoint_every=0.02", "--set", "output.frame_every=0.01"]
    whole, crashed = os.path.join(tmp, "whole"), os.path.join(tmp, "killed")
    marker = os.path.join(tmp, "paused")
    try:
        for d in (whole, crashed):
            shutil.rmtree(d, ignore_errors=True)
        t0 = time.monotonic()
        code, out = run(a.shearcell, "run", a.config, "--out", whole, *sets)
        if code != 0:
            sys.exit("the uninterrupted run failed:\n" + out)
        print(f"uninterrupted run: {time.monotonic() - t0:.1f} s")
        ended = False
        started = False
        while tally.kills < a.kills and not ended:
            if started:
                cmd = [a.faults, "resume", crashed, "--threads", "1"]
                tally.resumes += 1
            else:
                shutil.rmtree(crashed, ignore_errors=True)
                cmd = [a.faults, "run", a.config, "--out", crashed, *sets]
            ended, err = kill_once(cmd, crashed, marker, rng, tally)
            if "Traceback" in err or "terminate called" in err:
                tally.mismatches.append(f"kill {tally.kills}: {err.strip()[:300]}")
            # Killed before its first checkpoint: start it again.
            started = bool(glob.glob(os.path.join(crashed, "checkpoints", "*.h5")))
            if not started:
                tally.restarts += 1
        if ended:
            tally.mismatches.append(f"the run ended after {tally.kills} kills: make it longer "
                                    f"(--until) for {a.kills} kills")
        code, out = run(a.shearcell, "resume", crashed, "--threads", "2")
        tally.resumes += 1
        if code != 0:
            tally.mismatches.append("the final resume failed: " + out.strip()[-300:])
        compare(whole, crashed, h5py, tally)
        code_a, ckpts_a, final_a = logged(whole, a.shearcell)
        code_b, ckpts_b, final_b = logged(crashed, a.shearcell)
        if code_b != 0:
            tally.mismatches.append("`log` finds the killed run's hash chain broken")
        if ckpts_a != ckpts_b:
            tally.mismatches.append(
                f"logged checkpoints differ: {sorted(set(ckpts_a.items()) ^ set(ckpts_b.items()))[:4]}")
        if final_a is None or final_a != final_b:
            tally.mismatches.append(f"final state hash {final_a} (whole) vs {final_b} (killed)")
        print(f"final state hash: {final_a} (whole), {final_b} (killed and resumed)")
        print(f"checkpoints compared: {len(ckpts_a)}, frame segments compared: "
              f"{len(glob.glob(os.path.join(whole, 'frames', '*.h5')))}")
        if a.replay:
            code, out = run(a.shearcell, "replay", crashed, "--jobs", "2")
            print("replay of the killed run: " + ("verified" if code == 0 else "FAILED"))
            if code != 0:
                tally.mismatches.append("replay: " + out.strip()[-300:])
        tally.report()
        ok = not tally.mismatches and tally.live == tally.kills
        sys.exit(0 if ok else 1)
    finally:
        if not a.keep:
            shutil.rmtree(tmp, ignore_errors=True)


if __name__ == "__main__":
    main()
