#!/usr/bin/env python3
"""Overhead of stepping from Python: the 40-robot Table III run (Vig and Adams)
stepped with one Python call per step, against the same run stepped by the C++
loop (Run.run_to_end), best of N repetitions each. Prints both and the ratio.

  PYTHONPATH=build/tools/python /usr/bin/python3 tools/python/bench_step.py [-n 3] [FILE]
"""
import argparse
import time

import coalesce


def python_loop(scenario):
    run = coalesce.Run(scenario)
    start = time.perf_counter()
    while not run.done:
        run.step()
    seconds = time.perf_counter() - start
    return seconds, run.finish()


def cpp_loop(scenario):
    run = coalesce.Run(scenario)
    start = time.perf_counter()
    result = run.run_to_end()
    return time.perf_counter() - start, result


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("file", nargs="?", default="scenarios/papers/vig_adams_table3_reading1_run.yaml")
    ap.add_argument("-n", type=int, default=3, help="repetitions of each (best is kept)")
    args = ap.parse_args()
    scenario = coalesce.load(args.file)
    py_best = cpp_best = float("inf")
    for _ in range(args.n):
        # Alternated, so a change in the machine's load touches both alike.
        seconds, py_result = python_loop(scenario)
        py_best = min(py_best, seconds)
        seconds, cpp_result = cpp_loop(scenario)
        cpp_best = min(cpp_best, seconds)
    # Same run both ways, or the timing compares different work.
    assert py_result["tasks"] == cpp_result["tasks"] and py_result["motions"] == cpp_result["motions"]
    steps = cpp_result["steps"]
    print(f"scenario        {args.file} ({len(scenario.robots)} robots, {steps} steps)")
    print(f"python loop     {py_best:.3f} s  ({py_best / steps * 1e6:.1f} us/step)")
    print(f"c++ loop        {cpp_best:.3f} s  ({cpp_best / steps * 1e6:.1f} us/step)")
    print(f"ratio           {py_best / cpp_best:.3f}  (python / c++, best of {args.n})")


if __name__ == "__main__":
    main()
