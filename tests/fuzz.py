#!/usr/bin/python3
"""Fuzzed input (issue 10): mutate the shipped configs, a particle CSV and a run's event log
(wrong types, huge and tiny numbers, NaN/inf text, missing sections, duplicate keys,
truncated files, binary garbage, very long lines), then run `check`, a short `run`, `log`,
`replay` and `resume` on each case. A case fails when a command
  - dies by a signal, or exits with a status other than 0, 1, 2 or 3 (a sanitizer's report
    counts: run with the -DSHEARCELL_SANITIZE=ON build, it exits 99 or prints its report);
  - takes longer than --timeout seconds;
  - exits 2 with a message that does not name the file, and the key or the line;
or when log, replay and resume disagree on a run directory: one of them refuses it (2)
where replay accepts it, or replay refuses it where log and resume both accept it.
Each case k is drawn from Random(f"{seed}:{k}"), so `--seed S --only K` replays one case.

usage: fuzz.py SHEARCELL SOURCE_DIR [--cases N] [--seed S] [--only K] [--timeout T]
                                    [--keep DIR] [-v]
"""
import argparse
import glob
import os
import random
import re
import shutil
import subprocess
import sys
import tempfile
import time

SANITIZER_ENV = {"ASAN_OPTIONS": "exitcode=99:detect_leaks=1",
                 "UBSAN_OPTIONS": "halt_on_error=1:exitcode=98:print_stacktrace=1"}
SANITIZER_TEXT = ("AddressSanitizer", "LeakSanitizer", "runtime error:", "terminate called")

ODD_VALUES = ['"text"', "true", "[1, 2]", "{ a = 1 }", "1979-05-27", "", "nan", "inf", "-inf",
              "+nan", "1e308", "-1e308", "1e-320", "0", "-0.0", "-1", "1e400", "0x7fffffffffffffff",
              "9223372036854775808", "-9223372036854775809", "1_000", "4294967297", "1.", ".5",
              "0.0000001", "123456789012345678901234567890", '"nan"', "'inf'", "1e-9", "3e9"]


def garbage(rng, n):
    return bytes(rng.randrange(256) for _ in range(n))


def byte_edit(rng, kind, data):
    """`garbage`: random bytes inserted somewhere; `truncate`: cut at a random byte."""
    if kind == "garbage":
        at = rng.randint(0, len(data))
        return data[:at] + garbage(rng, rng.randint(1, 64)) + data[at:]
    if kind == "truncate":
        return data[:rng.randint(0, len(data))]
    return data


def mutate_toml(rng, text, schema):
    """One to three mutations of a TOML text; returns (bytes, what was done)."""
    lines = text.split("\n")
    done = []
    for _ in range(rng.randint(1, 3)):
        kv = [i for i, l in enumerate(lines) if re.match(r"\s*[A-Za-z_]+\s*=", l)]
        heads = [i for i, l in enumerate(lines) if l.startswith("[")]
        kind = rng.choice(["value", "value", "value", "type", "drop_line", "drop_section",
                           "duplicate_key", "duplicate_section", "unknown_key", "new_key",
                           "long_line", "garbage", "truncate", "empty"])
        if kind in ("value", "type") and kv:
            i = rng.choice(kv)
            key = lines[i].split("=")[0]
            lines[i] = key + "= " + rng.choice(ODD_VALUES)
        elif kind == "drop_line" and lines:
            del lines[rng.randrange(len(lines))]
        elif kind == "drop_section" and heads:
            i = rng.choice(heads)
            j = i + 1
            while j < len(lines) and not lines[j].startswith("["):
                j += 1
            del lines[i:j]
        elif kind == "duplicate_key" and kv:
            i = rng.choice(kv)
            lines.insert(i + 1, lines[i])
        elif kind == "duplicate_section" and heads:
            i = rng.choice(heads)
            lines.append(lines[i])
        elif kind == "unknown_key":
            lines.insert(rng.randint(0, len(lines)), "bogus_key_%d = 1" % rng.randrange(100))
        elif kind == "new_key":
            key = rng.choice(schema)
            section, name = key.rsplit(".", 1) if "." in key else ("", key)
            lines += ([f"[{section}]"] if section else []) + [f"{name} = {rng.choice(ODD_VALUES)}"]
        elif kind == "long_line":
            n = rng.choice([1000, 100000, 1000000])
            lines.insert(rng.randint(0, len(lines)),
                         rng.choice(["# " + "x" * n, "k" * n + " = 1", "seed = " + "9" * n,
                                     'scene = "' + "c" * n + '"']))
        elif kind == "empty":
            lines = []
        done.append(kind)
        if kind in ("garbage", "truncate"):
            data = byte_edit(rng, kind, "\n".join(lines).encode())
            lines = data.decode("utf-8", "replace").split("\n")
    return "\n".join(lines).encode(), done


def mutate_csv(rng, text):
    lines = text.split("\n")
    done = []
    for _ in range(rng.randint(1, 3)):
        kind = rng.choice(["cell", "cell", "cell", "drop_column", "add_column", "header",
                           "duplicate_row", "drop_rows", "long_line", "garbage", "truncate",
                           "crlf", "empty"])
        rows = [i for i in range(1, len(lines)) if lines[i]]
        if kind == "cell" and rows:
            i = rng.choice(rows)
            cells = lines[i].split(",")
            cells[rng.randrange(len(cells))] = rng.choice(ODD_VALUES + ["-7.4e-3", "abc", "1e30"])
            lines[i] = ",".join(cells)
        elif kind == "drop_column" and rows:
            i = rng.choice(rows)
            lines[i] = ",".join(lines[i].split(",")[:-1])
        elif kind == "add_column" and rows:
            lines[rng.choice(rows)] += ",1"
        elif kind == "header" and lines:
            lines[0] = rng.choice(["", "id,x,y", lines[0].upper(), lines[0] + ",extra"])
        elif kind == "duplicate_row" and rows:
            i = rng.choice(rows)
            lines.insert(i, lines[i])
        elif kind == "drop_rows" and rows:
            del lines[1:rng.randint(1, len(lines))]
        elif kind == "long_line":
            lines.insert(rng.randint(1, max(1, len(lines))), "1," * rng.choice([1000, 200000]))
        elif kind == "crlf":
            lines = [l + "\r" for l in lines]
        elif kind == "empty":
            lines = []
        done.append(kind)
        if kind in ("garbage", "truncate"):
            data = byte_edit(rng, kind, "\n".join(lines).encode())
            lines = data.decode("latin-1").split("\n")
    return "\n".join(lines).encode("latin-1", "replace"), done


def mutate_log(rng, text):
    lines = text.split("\n")[:-1]
    done = []
    for _ in range(rng.randint(1, 2)):
        kind = rng.choice(["digit", "digit", "delete", "swap", "append", "duplicate",
                           "truncate", "garbage", "long_line", "empty", "field"])
        if kind == "digit" and lines:
            i = rng.randrange(len(lines))
            digits = [m.start() for m in re.finditer(r"\d", lines[i])]
            if digits:
                at = rng.choice(digits)
                lines[i] = lines[i][:at] + str((int(lines[i][at]) + 1) % 10) + lines[i][at + 1:]
        elif kind == "delete" and lines:
            del lines[rng.randrange(len(lines))]
        elif kind == "swap" and len(lines) > 1:
            i = rng.randrange(len(lines) - 1)
            lines[i], lines[i + 1] = lines[i + 1], lines[i]
        elif kind == "append" and lines:
            lines.append(rng.choice(['{"seq":999,"type":"run_finished"}', lines[-1], "{}", "[",
                                     '{"seq":' + "9" * 40 + "}"]))
        elif kind == "duplicate" and lines:
            i = rng.randrange(len(lines))
            lines.insert(i, lines[i])
        elif kind == "field" and lines:
            i = rng.randrange(len(lines))
            lines[i] = re.sub(r'"(step|time|seq)":[^,]*', lambda m: f'"{m.group(1)}":' +
                              rng.choice(["nan", "-1", "1e400", '"x"', "null", "18446744073709551616"]),
                              lines[i], count=1)
        elif kind == "long_line":
            lines.insert(rng.randint(0, len(lines)), '{"seq":1,"type":"' + "x" * 300000 + '"}')
        elif kind == "empty":
            lines = []
        done.append(kind)
        if kind in ("garbage", "truncate"):
            data = byte_edit(rng, kind, "".join(l + "\n" for l in lines).encode())
            lines = data.decode("latin-1").split("\n")
            lines = lines[:-1] if data.endswith(b"\n") else lines
    return "".join(l + "\n" for l in lines).encode("latin-1", "replace"), done


class Runner:
    def __init__(self, binary, timeout, verbose):
        self.binary, self.timeout, self.verbose = binary, timeout, verbose
        self.env = dict(os.environ, **SANITIZER_ENV)
        self.statuses = {}
        self.failures = []
        self.commands = 0

    def __call__(self, case, args, file_named, keys, cwd, removed=False):
        """Run one command; check its status and, for exit 2, its message."""
        self.commands += 1
        t0 = time.monotonic()
        try:
            p = subprocess.run([self.binary] + args, capture_output=True, cwd=cwd, env=self.env,
                               timeout=self.timeout)
        except subprocess.TimeoutExpired:
            self.failures.append(f"case {case}: {args[0]} took over {self.timeout} s")
            return None
        err = p.stderr.decode("utf-8", "replace")
        code = p.returncode
        self.statuses[(args[0], code)] = self.statuses.get((args[0], code), 0) + 1
        if self.verbose:
            print(f"  case {case} {args[0]}: {code} {time.monotonic() - t0:.2f} s {err.strip()[:160]!r}")
        if code < 0 or code not in (0, 1, 2, 3) or any(s in err for s in SANITIZER_TEXT):
            self.failures.append(f"case {case}: {' '.join(args[:2])} exit {code}: {err.strip()[-600:]}")
        elif code == 2:
            names_file = any(f in err for f in file_named)
            names_where = re.search(r"line \d+|:\d+:|key '|'[a-z_]+(\.[a-z_]+)*'", err) or \
                any(k in err for k in keys)
            if removed:  # a missing file: naming it is the whole answer
                names_where = os.path.basename(file_named[0]) in err
            if not (names_file and names_where):
                self.failures.append(f"case {case}: {args[0]} exit 2 without naming the file "
                                     f"{file_named[0]} and the key or line: {err.strip()[:300]!r}")
        return code


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("binary")
    ap.add_argument("source_dir")
    ap.add_argument("--cases", type=int, default=1000)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--only", type=int)
    ap.add_argument("--timeout", type=float, default=60.0)
    ap.add_argument("--keep")
    ap.add_argument("-v", "--verbose", action="store_true")
    a = ap.parse_args()
    binary = os.path.abspath(a.binary)
    src = a.source_dir
    tmp = a.keep or tempfile.mkdtemp(prefix="shearcell-fuzz-")
    os.makedirs(tmp, exist_ok=True)
    runner = Runner(binary, a.timeout, a.verbose)
    t_start = time.monotonic()
    try:
        schema = [l.split("`")[1] for l in subprocess.run([binary, "keys"], capture_output=True,
                  text=True).stdout.splitlines() if l.startswith("| `")]
        configs = sorted(glob.glob(os.path.join(src, "configs", "*.toml")) +
                         glob.glob(os.path.join(src, "configs", "paper", "*.toml")) +
                         glob.glob(os.path.join(src, "configs", "scaling", "*.toml")) +
                         [os.path.join(src, "tests", "data", "small_cell.toml")])
        small = os.path.join(src, "tests", "data", "small_cell.toml")
        # A run to take a particle file and an event log from.
        base = os.path.join(tmp, "base")
        shutil.rmtree(base, ignore_errors=True)
        p = subprocess.run([binary, "run", small, "--out", base, "--until", "0.3", "--threads", "1",
                            "--set", "output.checkpoint_every=0.1"], capture_output=True, text=True)
        if p.returncode != 0:
            sys.exit("the base run failed: " + p.stderr)
        csv_text = open(os.path.join(base, "final_state.csv")).read()
        log_text = open(os.path.join(base, "events.jsonl")).read()
        config_text = open(os.path.join(base, "config.toml")).read()
        particles_toml = 'scene = "particles"\n[particles]\nfile = "disks.csv"\nuntil = 0.0005\n'
        kinds = {}
        cases = [a.only] if a.only is not None else range(a.cases)
        for k in cases:
            rng = random.Random(f"{a.seed}:{k}")
            d = os.path.join(tmp, f"case{k}")
            shutil.rmtree(d, ignore_errors=True)
            os.makedirs(d)
            kind = rng.choice(["config"] * 5 + ["csv"] * 2 + ["log"] * 3)
            if kind == "config":
                source = rng.choice(configs)
                data, done = mutate_toml(rng, open(source).read(), schema)
                if rng.random() < 0.3:  # a particles scene's config
                    data, done = mutate_toml(rng, particles_toml, schema)
                    open(os.path.join(d, "disks.csv"), "w").write(csv_text)
                cfg = os.path.join(d, "c.toml")
                open(cfg, "wb").write(data)
                named = [cfg, "c.toml", "disks.csv"]
                code = runner(k, ["check", cfg], named, schema, d)
                if code == 0:
                    runner(k, ["run", cfg, "--out", os.path.join(d, "run"), "--until", "0.002",
                               "--threads", "1"], named, schema, d)
            elif kind == "csv":
                data, done = mutate_csv(rng, csv_text)
                open(os.path.join(d, "disks.csv"), "wb").write(data)
                cfg = os.path.join(d, "p.toml")
                open(cfg, "w").write(particles_toml)
                named = [os.path.join(d, "disks.csv"), "disks.csv"]
                code = runner(k, ["check", cfg], named, schema, d)
                if code == 0:
                    runner(k, ["run", cfg, "--out", os.path.join(d, "run"), "--threads", "1"],
                           named, schema, d)
            else:
                run_dir = os.path.join(d, "run")
                shutil.copytree(base, run_dir)
                target = rng.choice(["events.jsonl"] * 4 + ["events.head", "config.toml"])
                path = os.path.join(run_dir, target)
                if target == "events.jsonl":
                    data, done = mutate_log(rng, log_text)
                elif target == "events.head":
                    data, done = mutate_log(rng, open(path).read())
                else:
                    data, done = mutate_toml(rng, config_text, schema)
                removed = rng.random() < 0.05
                if removed:
                    os.remove(path)
                    done = ["removed"]
                else:
                    open(path, "wb").write(data)
                done = [target + ":" + x for x in done]
                named = [path, target, run_dir]
                # The oracle: replay and the tools that read this file agree on whether the
                # run directory is readable: one that resume (or, for an event-log file, log)
                # accepts is not refused by replay, and one that replay accepts is not
                # refused by all of them. Acceptance is exit 0 (replay's 1 says it found the
                # damage: a tampered log that resume took silently fails here). Replay and
                # resume run on copies.
                replay_dir, resume_dir = run_dir + "-replay", run_dir + "-resume"
                for copy in (replay_dir, resume_dir):
                    shutil.copytree(run_dir, copy)
                c_log = runner(k, ["log", run_dir], named, schema, d, removed)
                c_replay = runner(k, ["replay", replay_dir, "--jobs", "1"],
                                  [f.replace(run_dir, replay_dir) for f in named], schema, d, removed)
                c_resume = runner(k, ["resume", resume_dir, "--until", "0.32", "--threads", "1"],
                                  [f.replace(run_dir, resume_dir) for f in named], schema, d, removed)
                readers = {"resume": c_resume}
                if target != "config.toml":
                    readers["log"] = c_log
                if None not in (c_replay, *readers.values()):
                    accepted = [t for t, c in readers.items() if c == 0]
                    replay_accepts = c_replay == 0
                    if (accepted and not replay_accepts) or (replay_accepts and not accepted):
                        runner.failures.append(
                            f"case {k}: replay (exit {c_replay}) and "
                            + ", ".join(f"{t} (exit {c})" for t, c in readers.items())
                            + f" disagree on {', '.join(done)}")
            for x in done:
                kinds[f"{kind}/{x}"] = kinds.get(f"{kind}/{x}", 0) + 1
            if not a.keep and not any(f.startswith(f"case {k}:") for f in runner.failures):
                shutil.rmtree(d, ignore_errors=True)
        n = len(cases)
        print(f"{n} cases, {runner.commands} commands in {time.monotonic() - t_start:.0f} s; "
              f"failures: {len(runner.failures)}")
        print("exit statuses: " + ", ".join(f"{c} {s}: {m}" for (c, s), m in sorted(runner.statuses.items())))
        print("mutations: " + ", ".join(f"{k} {m}" for k, m in sorted(kinds.items())))
        for f in runner.failures:
            print("FAIL " + f)
        sys.exit(1 if runner.failures else 0)
    finally:
        if not a.keep:
            shutil.rmtree(tmp, ignore_errors=True)


if __name__ == "__main__":
    main()
