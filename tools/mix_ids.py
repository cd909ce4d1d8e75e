#!/usr/bin/python3
"""Renumber the disks of a particle CSV (id,x,y,vx,vy,spin,diameter,mass,fixed) at random.

A long-sheared cell has its ids mixed in space: neighbours no longer have nearby ids. This
makes such a state from any other (for benchmarks: `shearcell bench` on a particles scene
of the mixed file against the original shows what the id order costs).

Usage: tools/mix_ids.py IN.csv OUT.csv [--seed S]
"""
import argparse
import csv
import random


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("inp")
    ap.add_argument("out")
    ap.add_argument("--seed", type=int, default=1)
    a = ap.parse_args()
    with open(a.inp, newline="") as f:
        rows = list(csv.reader(f))
    header, body = rows[0], rows[1:]
    if header[0] != "id":
        raise SystemExit(f"{a.inp}: line 1: the first column is '{header[0]}', not 'id'")
    random.Random(a.seed).shuffle(body)
    with open(a.out, "w", newline="") as f:
        w = csv.writer(f, lineterminator="\n")
        w.writerow(header)
        for k, row in enumerate(body):
            w.writerow([str(k)] + row[1:])


if __name__ == "__main__":
    main()
