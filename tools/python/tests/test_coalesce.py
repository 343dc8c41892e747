"""The Python module against the command: runs, poses, errors, allocation and a
Python method in physics, each compared with what C++ gives."""
import json
import math
import subprocess
import threading
import time

import numpy as np
import pytest

import coalesce
from conftest import EXE
from greedy import greedy

BOX_PUSH = "scenarios/box_push_live.yaml"
DEMO = "scenarios/demo.yaml"
GREEDY_RUN = "scenarios/papers/vig_adams_table2_reading1_run.yaml"

coalesce.register_method("py-greedy", "greedy, in Python (tests)", greedy)
coalesce._register_cpp_greedy("cpp-greedy")


def cli(*args):
    return subprocess.run([EXE, *args], capture_output=True, text=True)


def test_stepped_run_passes_its_expectations():
    run = coalesce.Run(coalesce.load(BOX_PUSH))
    steps = 0
    while not run.done:
        run.step()
        steps += 1
    result = run.finish()
    assert steps == result["steps"] > 0
    assert math.isclose(run.time, run.end_time) and 40.0 <= run.time < 40.0 + 1e-3  # whole steps
    assert result["passed"], result["criteria"]
    assert [t["state"] for t in result["tasks"]] == ["succeeded"]
    assert sorted(result["tasks"][0]["coalition"]) == ["p1", "p2"]
    assert run.tasks() == result["tasks"]


def test_poses_follow_the_command_run(tmp_path):
    out = tmp_path / "demo"
    done = cli("run", DEMO, "--seed", "3", "--duration", "6", "--out", str(out), "--quiet", "--no-video")
    assert done.returncode == 0, done.stderr
    lines = (out / "trajectories.csv").read_text().splitlines()
    header = lines[0].split(",")
    rows = [dict(zip(header, line.split(","))) for line in lines[1:]]
    run = coalesce.Run(coalesce.load(DEMO), seed=3, duration=6.0, record_every=1)
    run.run_to_end()
    traj, times = run.trajectory, run.trajectory_times
    ids = run.body_ids
    assert traj.shape == (len(times), len(ids), 3)
    np.testing.assert_array_equal(traj[-1], run.poses())
    compared = 0
    for row in rows:
        k = int(np.argmin(np.abs(times - float(row["t"]))))
        assert abs(times[k] - float(row["t"])) < 1e-6
        b = ids.index(row["body"]) if "body" in row else ids.index(row["id"])
        np.testing.assert_allclose(traj[k, b], [float(row["x"]), float(row["y"]), float(row["theta"])],
                                   atol=1e-8)  # the file has nine decimals
        compared += 1
    assert compared > 100
    # The robots did move (wander and script), so the comparison is not of
    # bodies at rest.
    first, last = traj[0, run.robot_bodies], traj[-1, run.robot_bodies]
    assert np.max(np.hypot(*(last - first)[:, :2].T)) > 0.5


def test_bad_file_raises_load_error_with_its_position(tmp_path):
    text = open(BOX_PUSH).read().replace("duration: 40", "duration: forty")
    bad = tmp_path / "bad.yaml"
    bad.write_text(text.replace("world: worlds/", "world: " + str(coalesce_root() / "worlds") + "/"))
    line = 1 + bad.read_text().splitlines().index("duration: forty")
    with pytest.raises(coalesce.LoadError) as err:
        coalesce.load(str(bad))
    assert isinstance(err.value, ValueError)
    assert (err.value.file, err.value.line, err.value.key) == (str(bad), line, "duration")
    assert str(err.value).startswith(f"{bad}:{line}:")
    # The same line the command prints.
    done = cli("run", str(bad), "--out", str(tmp_path / "o"), "--quiet", "--no-video")
    assert done.returncode == 2
    assert done.stderr.strip() == str(err.value)


def coalesce_root():
    from conftest import ROOT
    return ROOT


PROBLEM = {
    "resource_space": {
        "bumper": {"rarity": 2, "attributes": {"push": {"max": 20, "combine": "sum"}}},
        "laser": {"rarity": 1, "attributes": {"range": {"max": 8, "combine": "max"}}},
    },
    "robots": [
        {"id": "a", "devices": [{"kind": "bumper", "push": 12}]},
        {"id": "b", "devices": [{"kind": "bumper", "push": 8}, {"kind": "laser", "range": 6}]},
        {"id": "c", "devices": [{"kind": "laser", "range": 8}]},
        {"id": "d", "devices": [{"kind": "bumper", "push": 15}]},
    ],
    "tasks": [
        {"id": "push", "value": 50, "needs": [{"kind": "bumper", "count": 2, "min": {"push": 10}}]},
        {"id": "watch", "value": 20, "needs": [{"kind": "laser", "min": {"range": 7}}]},
        {"id": "both", "value": 30, "needs": [{"kind": "laser"}, {"kind": "bumper"}]},
    ],
    "allocation": {"method": "optimal"},
}


@pytest.mark.parametrize("method", ["optimal", "leader-follower", "vig-adams", "hierarchical"])
def test_allocate_on_a_dict_equals_the_command_on_the_same_file(tmp_path, method):
    path = tmp_path / "problem.json"
    path.write_text(json.dumps(PROBLEM))
    done = cli("allocate", str(path), "--method", method, "--json")
    assert done.returncode in (0, 1), done.stderr
    expected = json.loads(done.stdout.splitlines()[0])
    got = coalesce.allocate(PROBLEM, method)
    assert_same(got, expected)
    assert_same(coalesce.allocate(str(path), method), expected)
    if method == "optimal":
        assert got["total_value"] == 100


def test_allocate_on_a_paper_file_equals_the_command():
    path = "scenarios/papers/vig_adams_table1_reading1.yaml"
    expected = json.loads(cli("allocate", path, "--json").stdout.splitlines()[0])
    got = coalesce.allocate(path)
    assert got["assignments"], "the paper's problem assigns coalitions"
    assert_same(got, expected)


def test_allocate_bad_dict_raises_with_the_loaders_message():
    bad = json.loads(json.dumps(PROBLEM))
    bad["tasks"][0]["needs"][0]["count"] = "two"
    with pytest.raises(coalesce.LoadError) as err:
        coalesce.allocate(bad)
    assert err.value.file == "<dict>" and err.value.line > 1
    assert "tasks[0].needs[0].count: expected" in str(err.value)


def assert_same(got, expected):
    """Equal as JSON values, numbers to 1e-9 (the command prints them rounded)."""
    if isinstance(expected, dict):
        assert isinstance(got, dict) and sorted(got) == sorted(expected), (got, expected)
        for k in expected:
            assert_same(got[k], expected[k])
    elif isinstance(expected, list):
        assert isinstance(got, list) and len(got) == len(expected), (got, expected)
        for g, e in zip(got, expected):
            assert_same(g, e)
    elif isinstance(expected, (int, float)) and not isinstance(expected, bool):
        assert math.isclose(got, expected, rel_tol=1e-9, abs_tol=1e-9), (got, expected)
    else:
        assert got == expected


def test_python_method_in_physics_equals_the_same_method_in_cpp():
    calls = []

    def counting(problem, params):
        calls.append(problem["time"])
        return greedy(problem, params)

    coalesce.register_method("py-greedy-counted", "greedy, counted", counting)
    scenario = coalesce.load(GREEDY_RUN)
    py_run = coalesce.Run(scenario, method="py-greedy-counted")
    while not py_run.done:
        py_run.step()
    py_result = py_run.finish()
    cpp_result = coalesce.Run(scenario, method="cpp-greedy").run_to_end()
    assert len(calls) >= 1  # the live loop asked the Python method
    py_tasks, cpp_tasks = py_result["tasks"], cpp_result["tasks"]
    assert py_tasks == cpp_tasks
    assert sum(t["state"] == "succeeded" for t in py_tasks) >= 1
    assert all(t["coalition"] for t in py_tasks if t["state"] == "succeeded")
    assert py_result["motions"] == cpp_result["motions"]


def test_python_method_errors_raise_from_step():
    coalesce.register_method("py-bad", "answers a robot that is not there",
                             lambda problem, params: [{"task": 0, "robots": ["nobody"]}])
    run = coalesce.Run(coalesce.load(BOX_PUSH), method="py-bad")
    with pytest.raises(ValueError, match=r"py-bad\[0\]\.robots\[0\]: expected a robot id"):
        run.step(2000)


def test_register_method_rejects_a_taken_name():
    with pytest.raises(ValueError, match="registered already"):
        coalesce.register_method("optimal", "again", greedy)
    assert ("py-greedy", "greedy, in Python (tests)") in coalesce.methods()


def test_python_controller_drives_robots_without_a_task():
    seen = []

    class Circle:
        def update(self, time, readings):
            seen.append(readings)
            return (0.15, 0.25)  # 0.2 m/s forward, turning left at 0.3 rad/s

    scenario = coalesce.load(BOX_PUSH)
    run = coalesce.Run(scenario, duration=4.0,
                       controller=lambda robot_id, index: Circle() if robot_id == "p3" else None)
    start = run.robot_poses()[run.robot_ids.index("p3")].copy()
    run.run_to_end()
    end = run.robot_poses()[run.robot_ids.index("p3")]
    # idle in the file; the Python controller turns it left along an arc
    assert np.hypot(*(end - start)[:2]) > 0.4
    assert 0.6 < end[2] - start[2] < 1.8
    assert seen and seen[0]["robot_id"] == "p3"
    assert {d["kind"] for d in seen[-1]["devices"]} >= {"bumper"}


def test_readings_are_python_values():
    run = coalesce.Run(coalesce.load(BOX_PUSH), duration=1.0)
    run.step(20)
    r = run.readings("w1")
    by_index = run.readings(run.robot_ids.index("w1"))
    assert r["robot_id"] == by_index["robot_id"] == "w1"
    laser = [d for d in r["devices"] if d["kind"] == "laser"][0]
    np.testing.assert_array_equal(laser["ranges"], [d for d in by_index["devices"] if d["kind"] == "laser"][0]["ranges"])
    assert laser["valid"] and isinstance(laser["ranges"], np.ndarray)
    assert laser["ranges"].shape == laser["bearings"].shape and laser["ranges"].size > 0
    assert np.all((laser["ranges"] >= 0) & (laser["ranges"] <= laser["max_range"]))
    assert np.any(laser["ranges"] < laser["max_range"])  # the arena's walls are in range


def test_step_releases_the_gil():
    # While a worker thread steps a run in C++, this thread keeps running:
    # the longest pause it sees is a small part of the stepping time. With the
    # GIL held through the call, it would pause for all of it.
    run = coalesce.Run(coalesce.load("scenarios/papers/vig_adams_table3_reading1_run.yaml"))
    worker = threading.Thread(target=run.step, args=(10**6,))
    start = time.perf_counter()
    last, longest = start, 0.0
    worker.start()
    while worker.is_alive():
        now = time.perf_counter()
        longest = max(longest, now - last)
        last = now
    total = time.perf_counter() - start
    worker.join()
    assert run.done
    assert total > 0.1
    assert longest < 0.5 * total, (longest, total)
