#!/usr/bin/env python3
"""Probes `ricochet run` and `ricochet check` with the saved-row families of make_corpus.py applied to larger
states of every neighbourhood (the bases of doc/reliability.md: a run of 108 particles, a sheared CellList, a
dense NeighbourList, a ShearedNeighbourList, DSMC), and counts the outcomes: clean errors (status 3, one
line naming the file), acceptances, crashes (status >= 128), hangs (over 60 s) and files lost (an existing
-o state changed or a temporary left behind).

    python3 tests/bad_input/probe.py build/apps/ricochet [WORK_DIR]
"""
import glob
import gzip
import hashlib
import os
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import make_corpus  # noqa: E402

BASES = [
    ("run", ["--cells", "3,3,3", "--density", "0.5", "--seed", "2"]),
    ("sheared", ["--cells", "6,3,3", "--density", "0.5", "--alpha", "0.9", "--shear-rate", "1"]),
    ("dense", ["--cells", "4,4,4", "--density", "0.9"]),
    ("sheared_lists", ["--cells", "3,3,3", "--density", "0.8", "--alpha", "0.9", "--shear-rate", "1",
                       "--neighbourhood", "ShearedNeighbourList"]),
]
DSMC = ["--dsmc", "--samples", "256", "--density", "0.5", "--alpha", "0.9", "--shear-rate", "1"]


def sha(path):
    return hashlib.sha256(open(path, "rb").read()).hexdigest()


def main():
    ricochet = os.path.abspath(sys.argv[1])
    work = sys.argv[2] if len(sys.argv) > 2 else tempfile.mkdtemp()
    os.makedirs(work, exist_ok=True)
    os.chdir(work)
    sh = lambda *args: subprocess.run([ricochet, *args], check=True, capture_output=True)
    cases = []
    add = lambda name, data, *expect: cases.append((name, data, [e for e in expect if not e.startswith("@")]))
    for tag, options in BASES:
        sh("init", *options, "-o", f"{tag}_new.xml")
        sh("run", f"{tag}_new.xml", "--collisions", "1000", "-o", f"{tag}.xml", "--results", "r.xml", "-q")
        text = open(f"{tag}.xml").read()
        make_corpus.saved_row_families(add, [(tag, text)])
        if "<Cells>" in text:
            add(f"{tag}_cells_swapped.xml", make_corpus.swap_cells(text), "<Cells> entry")
        if "<Centres>" in text:
            add(f"{tag}_centre_far.xml", make_corpus.set_centre(text, 0, 0, str(float(
                make_corpus.section_rows(text, "Centres")[1][1][0]) + 0.45)), "<Centres> row 1")
    sh("init", *DSMC, "-o", "dsmc_new.xml")
    sh("run", "dsmc_new.xml", "--collisions", "1000", "-o", "dsmc.xml", "--results", "r.xml", "-q")
    add("dsmc_outside_box.xml", make_corpus.particle_row(open("dsmc.xml").read(), 3, 2, "-40"), "outside the box")
    sh("init", "--cells", "3,3,3", "-o", "kept.xml.gz")
    kept = sha("kept.xml.gz")
    tally = {"tried": 0, "clean errors": 0, "accepted": 0, "crashes": 0, "hangs": 0, "files lost": 0, "unclear": 0}
    for name, data, expect in cases:
        open(name, "wb").write(data if isinstance(data, bytes) else data.encode())
        for command in (["run", name, "--collisions", "2000", "-o", "kept.xml.gz", "--results", "k.results.xml", "-q"],
                        ["check", name]):
            tally["tried"] += 1
            try:
                p = subprocess.run([ricochet, *command], capture_output=True, text=True, errors="replace", timeout=60)
            except subprocess.TimeoutExpired:
                tally["hangs"] += 1
                print("HANG", command)
                continue
            message = p.stdout if command[0] == "check" else p.stderr
            if p.returncode >= 128 or p.returncode < 0:
                tally["crashes"] += 1
                print("CRASH", p.returncode, command)
            elif p.returncode == 0:
                tally["accepted"] += 1
                print("ACCEPTED", command)
            elif p.returncode == 3 and name in message and all(e in message for e in expect) and \
                    (command[0] == "check" or len(message.strip().split("\n")) == 1):
                tally["clean errors"] += 1
            else:
                tally["unclear"] += 1
                print("UNCLEAR", p.returncode, command, message[:300])
            if sha("kept.xml.gz") != kept or glob.glob("*.tmp.*"):
                tally["files lost"] += 1
                print("FILE LOST", command)
                sh("init", "--cells", "3,3,3", "-o", "kept.xml.gz")
    print(", ".join(f"{k} {v}" for k, v in tally.items()))


if __name__ == "__main__":
    main()
