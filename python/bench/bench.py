"""Speed of the Python package (figures in docs/PERFORMANCE.md).

    python python/bench/bench.py            # after: pip install ./python gymnasium

1. ``Vehicle.xdot`` on a (100000, n) array of states, per vehicle: rows per second.
2. ``Sim.step()`` from Python: the time per call of one integration step each, against the
   same steps taken inside one call (``step(steps=N)``): the difference is what Python adds.
3. A 600 s episode of the default Gymnasium task at 10 Hz control (zero action).

Each figure is the best of several repetitions (the machine's other load only slows runs).
"""

import time

import numpy as np

import fathom


def best(f, repeat=5):
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        f()
        times.append(time.perf_counter() - t0)
    return min(times)


def bench_xdot(rows=100_000):
    out = []
    for name, _ in fathom.vehicle_names():
        v = fathom.Vehicle(name)
        speed = 1.0 if name in ("otter", "file") else 1.5
        try:
            t = v.trim(speed)
            x, u = t["x"], t["u"]
        except ValueError:
            x, u = np.zeros(len(v.state_names)), np.zeros(len(v.command_names))
        rng = np.random.default_rng(0)
        xs = np.tile(x, (rows, 1)) + 1e-3 * rng.standard_normal((rows, len(x)))
        secs = best(lambda: v.xdot(xs, u))
        out.append((name, rows / secs))
    return out


def bench_step(scene, n=20_000):
    def one_by_one():
        sim.reset()
        for _ in range(n):
            sim.step()

    def in_one_call():
        sim.reset()
        sim.step(steps=n)

    def one_by_one_commanded():
        sim.reset()
        for _ in range(n):
            sim.step({"steering": 0.05})

    sim = fathom.Sim(scene)
    # Interleaved rounds, the best of each: the machine's other load only slows a round.
    inside = plain = commanded = float("inf")
    for _ in range(10):
        inside = min(inside, best(in_one_call, repeat=1) / n)
        plain = min(plain, best(one_by_one, repeat=1) / n)
        commanded = min(commanded, best(one_by_one_commanded, repeat=1) / n)
    return inside, plain - inside, commanded - inside


def bench_episode():
    from fathom.gym import Env

    env = Env()
    zero = np.zeros(2, dtype=np.float32)

    def episode():
        env.reset(seed=0)
        while True:
            _, _, terminated, truncated, _ = env.step(zero)
            if terminated or truncated:
                return

    return best(episode)


def main():
    print("| vehicle | Vehicle.xdot, (100000, n) rows/s |")
    print("|---|---|")
    for name, rate in bench_xdot():
        print(f"| {name} | {rate / 1e6:.2f} M |")
    inside, plain, commanded = bench_step(fathom.DEFAULT_TASK_SCENE)
    print()
    print(f"Sim.step (REMUS 100, RK4): {inside * 1e6:.2f} us per step inside one call; "
          f"Python adds {plain * 1e6:.2f} us per call, {commanded * 1e6:.2f} us with a "
          f"command dict")
    try:
        secs = bench_episode()
        print(f"Gymnasium: a 600 s episode at 10 Hz (6000 env.step) in {secs:.3f} s")
    except ImportError:
        print("Gymnasium: not installed, episode not measured")


if __name__ == "__main__":
    main()
