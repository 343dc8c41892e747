#!/usr/bin/python3
"""A real one-node Slurm cluster for `coalesce sweep --slurm` (CTest label slurm).

Starts MUNGE and Slurm as children of this test (no systemd, its own key,
socket folder, state and spool folders, random free ports, no cgroup
plugins), submits a small sweep through --slurm (a job array of shards and a
dependent collect job), waits for the collect job, and checks that the
collected results.csv, summary.csv and comparisons.csv equal a local sweep of
the same experiment in every column but the wall_ ones. The daemons are
stopped by their PIDs, and the test fails if any is still alive afterwards.

    slurm_test.py COALESCE_EXE SOURCE_DIR
Exit 0 passed, 1 failed; 77 (CTest's skip code) when Slurm is not installed.
"""
import csv
import io
import os
import shutil
import signal
import socket
import subprocess
import sys
import tempfile
import time

TINY = """name: tiny
world: {arena: {width: 5, height: 4}}
seed: 1
duration: 2.5
resource_space:
  gps: {rarity: 1, attributes: {}}
robot_types:
  rover:
    body: {shape: circle, radius: 0.2, mass: 6, wheel_base: 0.3, max_wheel_speed: 0.7, max_force: 20}
    devices: [{kind: gps, rate: 10}, {kind: odometry, rate: 10}, {kind: sonar, count: 8, range: 3, rate: 10}]
robots:
  - {id: a, type: rover, pose: [1.0, 2.0, 0.0]}
  - {id: b, type: rover, pose: [1.0, 1.0, 0.0]}
  - {id: c, type: rover, pose: [1.0, 3.0, 0.0]}
tasks:
  - {id: go, type: navigate, arrives: 0.2, value: 10, goal: [2.0, 2.0], radius: 0.3, deadline: 2.2, needs: [{kind: gps}]}
allocation: {method: optimal}
controllers: {default: {behavior: wander}}
render: {width: 64, height: 48, fov: false, sight_lines: false}
"""

EXPERIMENT = """name: slurm_small
scenarios: [{file: tiny.yaml}]
methods: [optimal, vig-adams, leader-follower]
seeds: {first: 1, count: 4}
faults: [none, {name: drive, drive: {p: 0.5, window: [0.5, 1.5]}}]
"""


def free_ports(n):
    socks, ports = [], []
    for _ in range(n):
        s = socket.socket()
        s.bind(("127.0.0.1", 0))
        socks.append(s)
        ports.append(s.getsockname()[1])
    for s in socks:
        s.close()
    return ports


def without_wall(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    keep = [i for i, name in enumerate(rows[0]) if not name.startswith("wall_")]
    out = io.StringIO()
    w = csv.writer(out, lineterminator="\n")
    for r in rows:
        w.writerow([r[i] for i in keep])
    return out.getvalue()


def alive(pid):
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    # A zombie child is dead for our purpose once reaped; wait() below reaps.
    with open(f"/proc/{pid}/stat") as f:
        return f.read().split(")")[-1].split()[0] != "Z"


def main():
    exe, source = sys.argv[1], sys.argv[2]
    for tool in ("munged", "mungekey", "slurmctld", "slurmd", "sbatch", "squeue"):
        if shutil.which(tool) is None and not os.path.exists(f"/usr/sbin/{tool}"):
            print(f"slurm_test: {tool} not installed (tools/install-deps installs Slurm): skipped")
            return 77
    t = tempfile.mkdtemp(prefix="coalesce-slurm-")
    procs = []
    env = dict(os.environ)
    failures = []
    try:
        munge = os.path.join(t, "munge")
        os.makedirs(munge)
        os.chmod(t, 0o755)
        os.chmod(munge, 0o755)  # munged checks its socket folder's mode
        key = os.path.join(munge, "munge.key")
        subprocess.run(["mungekey", "-c", "-k", key], check=True)
        os.chmod(key, 0o600)
        sock = os.path.join(munge, "munge.socket")
        procs.append(subprocess.Popen(
            ["munged", "-F", "--key-file", key, "--socket", sock, "--pid-file", os.path.join(munge, "munged.pid"),
             "--log-file", os.path.join(munge, "munged.log"), "--seed-file", os.path.join(munge, "munged.seed"),
             "--force"], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL))
        for d in ("state", "spool", "log"):
            os.makedirs(os.path.join(t, d))
        node = subprocess.run(["slurmd", "-C"], capture_output=True, text=True, check=True).stdout.splitlines()[0]
        node_name = node.split()[0].split("=")[1]
        ctld_port, d_port = free_ports(2)
        conf = os.path.join(t, "slurm.conf")
        with open(conf, "w") as f:
            f.write(f"""ClusterName=coalescetest
SlurmctldHost=localhost(127.0.0.1)
SlurmctldPort={ctld_port}
SlurmdPort={d_port}
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket={sock}
StateSaveLocation={t}/state
SlurmdSpoolDir={t}/spool
SlurmctldPidFile={t}/slurmctld.pid
SlurmdPidFile={t}/slurmd.pid
SlurmctldLogFile={t}/log/slurmctld.log
SlurmdLogFile={t}/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
MpiDefault=none
ReturnToService=2
SchedulerParameters=batch_sched_delay=0,sched_min_interval=0
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
{node} NodeAddr=127.0.0.1 State=UNKNOWN
PartitionName=debug Nodes={node_name} Default=YES MaxTime=INFINITE State=UP
""")
        env["SLURM_CONF"] = conf
        procs.append(subprocess.Popen(["slurmctld", "-D", "-f", conf], env=env,
                                      stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL))
        procs.append(subprocess.Popen(["slurmd", "-D", "-f", conf], env=env,
                                      stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL))
        deadline = time.time() + 60
        while time.time() < deadline:
            r = subprocess.run(["sinfo", "-h", "-o", "%T"], env=env, capture_output=True, text=True)
            if r.returncode == 0 and r.stdout.strip() in ("idle", "mixed", "allocated"):
                break
            time.sleep(0.2)
        else:
            raise RuntimeError("the node did not come up: " + open(f"{t}/log/slurmctld.log").read()[-2000:])

        with open(os.path.join(t, "tiny.yaml"), "w") as f:
            f.write(TINY)
        exp = os.path.join(t, "experiment.yaml")
        with open(exp, "w") as f:
            f.write(EXPERIMENT)
        slurm_out, local_out = os.path.join(t, "slurm-out"), os.path.join(t, "local-out")
        r = subprocess.run([exe, "sweep", exp, "--out", slurm_out, "--slurm", "--shards", "6", "--max-parallel", "2",
                            "--time", "10"], env=env, capture_output=True, text=True)
        print(r.stdout + r.stderr, end="")
        if r.returncode != 0:
            raise RuntimeError(f"--slurm exited {r.returncode}")
        array_id, collect_id = open(os.path.join(slurm_out, "slurm", "jobs")).read().split()
        deadline = time.time() + 240
        while time.time() < deadline:
            q = subprocess.run(["squeue", "-h", "-j", f"{array_id},{collect_id}"], env=env, capture_output=True,
                               text=True)
            if q.returncode == 0 and not q.stdout.strip() and os.path.exists(os.path.join(slurm_out, "results.csv")):
                break
            time.sleep(0.3)
        else:
            raise RuntimeError("the jobs did not finish: " + q.stdout)
        # The collect job ran by itself (afterany), from the status files.
        if not os.path.exists(os.path.join(slurm_out, "provenance.json")):
            failures.append("the dependent collect job wrote no provenance.json")
        n_status = len(os.listdir(os.path.join(slurm_out, "status")))
        if n_status != 24:
            failures.append(f"expected 24 status files, found {n_status}")

        r = subprocess.run([exe, "sweep", exp, "--out", local_out, "--jobs", "2"], env=env, capture_output=True,
                           text=True)
        if r.returncode != 0:
            raise RuntimeError("local sweep failed: " + r.stderr)
        for name in ("results.csv", "summary.csv"):
            a, b = without_wall(os.path.join(slurm_out, name)), without_wall(os.path.join(local_out, name))
            if a != b:
                failures.append(f"{name} differs between --slurm and the local sweep")
            elif name == "results.csv" and (a.count("\n") != 25 or ",ok," not in a):
                failures.append("results.csv does not hold 24 runs with outcomes:\n" + a)
        if open(os.path.join(slurm_out, "comparisons.csv")).read() != open(
                os.path.join(local_out, "comparisons.csv")).read():
            failures.append("comparisons.csv differs")
    except Exception as e:  # noqa: BLE001 - reported as a failure, then cleaned up
        failures.append(f"{type(e).__name__}: {e}")
    finally:
        # Stop by PID, newest first (slurmd, slurmctld, then munged).
        for p in reversed(procs):
            if p.poll() is None:
                p.send_signal(signal.SIGTERM)
        for p in reversed(procs):
            try:
                p.wait(timeout=15)
            except subprocess.TimeoutExpired:
                p.kill()
                p.wait()
        left = [p.pid for p in procs if alive(p.pid)]
        if left:
            failures.append(f"daemons still running: {left}")
        # slurmstepd of a job is a child of slurmd's session; none may remain.
        stray = subprocess.run(["pgrep", "-f", t], capture_output=True, text=True).stdout.split()
        stray = [s for s in stray if int(s) != os.getpid()]
        if stray:
            failures.append(f"processes of the cluster still running: {stray}")
        if not failures:
            shutil.rmtree(t, ignore_errors=True)
        else:
            print(f"slurm_test: kept {t} for inspection")
    for f in failures:
        print("FAIL:", f)
    if not failures:
        print("slurm_test: --slurm results equal the local sweep's (wall_ columns aside); cluster stopped")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
