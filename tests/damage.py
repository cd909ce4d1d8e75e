#!/usr/bin/python3
"""Damage as an adversary would do it (issue 10): change one value at a time in every
dataset and attribute of a checkpoint and of a frame segment, rewritten with h5py so that
HDF5's own checksums are valid again and only shearcell's state hash can catch it, and edit
every line of an event log (a changed digit, a deleted line, two lines swapped, a line
appended by hand). Checkpoint edits must be caught by `resume` (it falls back to the previous
checkpoint and says why, or refuses with exit 2 naming the file), frame edits by `replay`
(exit 1), log edits by `log` (exit 1) and by `resume` (which says what it dropped or
refuses). Prints the counts caught / tried per file kind.

usage: damage.py SHEARCELL PLUGIN_DIR CONFIG [--quick]
"""
import glob
import os
import shutil
import subprocess
import sys
import tempfile

import numpy as np


def run(*args):
    p = subprocess.run(list(args), capture_output=True, text=True)
    return p.returncode, p.stdout + p.stderr


def main(binary, plugin_dir, config, quick):
    os.environ["HDF5_PLUGIN_PATH"] = plugin_dir
    import h5py

    tmp = tempfile.mkdtemp(prefix="shearcell-damage-")
    tally = {}  # kind -> [caught, tried, missed names]

    def record(kind, name, caught):
        t = tally.setdefault(kind, [0, 0, []])
        t[1] += 1
        if caught:
            t[0] += 1
        else:
            t[2].append(name)

    try:
        base = os.path.join(tmp, "run")
        code, out = run(binary, "run", config, "--out", base, "--until", "0.6", "--threads", "1",
                        "--set", "output.checkpoint_every=0.25", "--set", "output.frame_every=0.1")
        assert code == 0, out
        ckpts = sorted(glob.glob(os.path.join(base, "checkpoints", "*.h5")))
        segments = sorted(glob.glob(os.path.join(base, "frames", "segment_*.h5")))

        def copy(name):
            d = os.path.join(tmp, name)
            shutil.copytree(base, d)
            lock = os.path.join(d, ".lock")
            if os.path.exists(lock):
                os.remove(lock)
            return d

        def targets(path):
            names = []
            with h5py.File(path, "r") as f:
                for a in f.attrs:
                    names.append(("attr", "/", a))
                def visit(name, obj):
                    for a in obj.attrs:
                        names.append(("attr", "/" + name, a))
                    if isinstance(obj, h5py.Dataset):
                        names.append(("data", "/" + name, None))
                f.visititems(visit)
            return names

        def alter(path, kind, obj, attr):
            with h5py.File(path, "r+") as f:
                if kind == "attr":
                    v = f[obj].attrs[attr]
                    if isinstance(v, (bytes, np.bytes_)):
                        b = bytearray(bytes(v))
                        b[len(b) // 2] ^= 0x01
                        f[obj].attrs.create(attr, np.bytes_(bytes(b)), dtype=f[obj].attrs.get_id(attr).dtype)
                    elif np.issubdtype(np.asarray(v).dtype, np.floating):
                        f[obj].attrs[attr] = np.asarray(v) * (1 + 1e-12) + 1e-300
                    else:
                        f[obj].attrs[attr] = np.asarray(v) + 1
                else:
                    d = f[obj]
                    a = d[...]
                    flat = a.reshape(-1)
                    k = flat.size // 2
                    if np.issubdtype(a.dtype, np.floating):
                        flat[k] = flat[k] * (1 + 1e-12) + 1e-300
                    else:
                        flat[k] = flat[k] ^ flat.dtype.type(1)
                    d[...] = a

        # Checkpoints: the newest one, every dataset and attribute.
        newest = ckpts[-1]
        names = targets(newest)
        for i, (kind, obj, attr) in enumerate(names):
            if quick and i % 3:
                continue
            d = copy(f"ckpt{i}")
            alter(os.path.join(d, "checkpoints", os.path.basename(newest)), kind, obj, attr)
            code, out = run(binary, "resume", d, "--until", "0.7", "--threads", "1")
            label = f"{obj}@{attr}" if attr else obj
            # Caught: resume skips it and says why, or refuses naming it; an edit of the build
            # identity (not state) is caught only by the warning naming the build that wrote it.
            if attr and attr.startswith("build_"):
                caught = code == 0 and "written by build" in out
            else:
                caught = (code == 0 and "skipping" in out and os.path.basename(newest) in out) or (
                    code == 2 and os.path.basename(newest) in out)
            record("checkpoint", label, caught)
            shutil.rmtree(d)

        # Frames: one closed segment, every dataset and attribute; replay must say mismatch.
        seg = segments[1]
        for i, (kind, obj, attr) in enumerate(targets(seg)):
            if quick and i % 2:
                continue
            d = copy(f"frame{i}")
            alter(os.path.join(d, "frames", os.path.basename(seg)), kind, obj, attr)
            code, out = run(binary, "replay", d, "--jobs", "2")
            # Caught: replay's mismatch verdict (exit 1), or a refusal naming the segment.
            caught = (code == 1 and "result = mismatch" in out) or (
                code == 2 and os.path.basename(seg) in out)
            record("frame segment", f"{obj}@{attr}" if attr else obj, caught)
            shutil.rmtree(d)

        # Event log: every line, four edits each.
        lines = open(os.path.join(base, "events.jsonl")).read().splitlines(keepends=True)
        for n in range(len(lines)):
            for edit in ("digit", "delete", "swap", "append"):
                if quick and (n + len(edit)) % 3:
                    continue
                if edit == "swap" and n + 1 >= len(lines):
                    continue
                new = list(lines)
                if edit == "digit":
                    line = new[n]
                    k = next(i for i in range(len(line) // 2, len(line)) if line[i].isdigit())
                    new[n] = line[:k] + str((int(line[k]) + 1) % 10) + line[k + 1:]
                elif edit == "delete":
                    del new[n]
                elif edit == "swap":
                    new[n], new[n + 1] = new[n + 1], new[n]
                else:
                    new.insert(n + 1, new[n])
                d = copy(f"log{n}{edit}")
                open(os.path.join(d, "events.jsonl"), "w").write("".join(new))
                lc, _ = run(binary, "log", d)
                rc, out = run(binary, "resume", d, "--until", "0.7", "--threads", "1")
                # resume either refuses, or says it dropped what followed the break.
                resume_saw = rc == 2 or "dropped" in out or "skipping" in out
                record("event log", f"line {n + 1} {edit}", lc == 1 and resume_saw)
                shutil.rmtree(d)
    finally:
        shutil.rmtree(tmp, ignore_errors=True)

    # At least this many edits of each kind must have been tried (a change that made the
    # targets vanish would otherwise pass with nothing tried).
    least = {"checkpoint": 10, "frame segment": 4, "event log": 10} if quick else {
        "checkpoint": 30, "frame segment": 8, "event log": 30}
    failed = 0
    for kind, need in least.items():
        caught, tried, missed = tally.get(kind, [0, 0, []])
        print(f"{kind}: {caught} of {tried} edits caught" +
              (f"; not caught: {', '.join(missed)}" if missed else ""))
        failed += tried - caught
        if tried < need:
            print(f"FAIL: {kind}: {tried} edits tried, fewer than {need}")
            failed += 1
    print(f"damage: {sum(t[0] for t in tally.values())} passed, {failed} failed")
    return 1 if failed else 0


if __name__ == "__main__":
    if len(sys.argv) < 4:
        sys.exit(__doc__)
    sys.exit(main(sys.argv[1], sys.argv[2], sys.argv[3], "--quick" in sys.argv[4:]))
