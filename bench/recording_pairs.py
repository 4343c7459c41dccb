#!/usr/bin/env python3
"""What a Rerun recording adds to a whole `fathom run`, as the median of interleaved pairs
(docs/PERFORMANCE.md, "Recording overhead").

    bench/recording_pairs.py [--rounds N] [--scene FILE] BIN [BIN ...] [-- RUN_ARGS ...]

Each round runs every binary with and without `-o FILE.rrd`, in an order shuffled with the
round's number as the seed, and times each command's wall clock. This VM's speed drifts by
up to 2x within minutes, so a ratio of two separate means mistakes the drift for the
recording's cost; the median of each round's pair does not. Give two binaries (say, a build
before and after a change) to compare them in one run on one machine.

The default scene is the one of `crates/fathom-rerun/benches/record.rs` (read from it, so
the two cannot drift apart): the paper's 2000 s diving run, one UDE-SMC, 20 Hz.
"""

import argparse
import os
import random
import re
import statistics
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
BENCH = os.path.join(ROOT, "crates", "fathom-rerun", "benches", "record.rs")


def bench_scene(directory):
    """The recording bench's scene, written to a file in `directory`."""
    source = open(BENCH, encoding="utf-8").read()
    found = re.search(r'const SCENE: &str = r#"(.*?)"#;', source, re.S)
    if not found:
        sys.exit(f"no SCENE in {BENCH}")
    path = os.path.join(directory, "recording-bench.toml")
    with open(path, "w", encoding="utf-8") as f:
        f.write(found.group(1))
    return path


def wall(cmd):
    start = time.perf_counter()
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    return time.perf_counter() - start


def main():
    argv = sys.argv[1:]
    extra = argv[argv.index("--") + 1 :] if "--" in argv else []
    argv = argv[: argv.index("--")] if "--" in argv else argv
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--rounds", type=int, default=40)
    parser.add_argument("--scene", help="a scene file (default: the recording bench's)")
    parser.add_argument("bins", nargs="+", help="fathom binaries to compare")
    args = parser.parse_args(argv)
    with tempfile.TemporaryDirectory() as work:
        scene = args.scene or bench_scene(work)
        rrd = os.path.join(work, "pair.rrd")
        times = {b: {False: [], True: []} for b in args.bins}
        for i in range(args.rounds):
            jobs = [(b, rec) for b in args.bins for rec in (False, True)]
            random.Random(i).shuffle(jobs)
            for b, rec in jobs:
                cmd = [b, "run", scene, "--quiet", *extra] + (["-o", rrd] if rec else [])
                times[b][rec].append(wall(cmd))
    for b in args.bins:
        plain, recorded = times[b][False], times[b][True]
        ratios = [r / p - 1 for p, r in zip(plain, recorded)]
        added = [r - p for p, r in zip(plain, recorded)]
        q1, _, q3 = statistics.quantiles(ratios, n=4)
        print(
            f"{b}: without {statistics.median(plain) * 1e3:.1f} ms, "
            f"with {statistics.median(recorded) * 1e3:.1f} ms (medians); "
            f"added {statistics.median(added) * 1e3:.1f} ms, "
            f"+{statistics.median(ratios) * 100:.1f} % (quartiles +{q1 * 100:.1f}, "
            f"+{q3 * 100:.1f} %) over {args.rounds} pairs"
        )


if __name__ == "__main__":
    main()
