"""The Dask back-end when the cluster fails: a lost worker, an unreachable or lost
scheduler. Real clusters only: a LocalCluster, or `dask scheduler` and `dask worker`
processes, killed with SIGKILL.

No timed assertion beyond "does not hang": each run must end within its wait plus
HANG_S, a bound a loaded 2-core machine meets many times over.
"""

import json
import os
import signal
import socket
import subprocess
import sys
import threading
import time
from pathlib import Path

import pytest

from loads.campaign import Campaign, execute, make_case, read_record, run_campaign, runner
from loads.campaign.dask_backend import ClusterLost
from loads.campaign.store import case_key, package_version

distributed = pytest.importorskip("dask.distributed")

#: A run stuck past its wait by this much (s) hangs: a modes case takes 0.1 s and a
#: scheduler answers in milliseconds, while a loaded machine stretches both tenfold.
HANG_S = 60.0

#: Longest wait (s) for a `dask` process to start: importing distributed takes 1-2 s
#: alone, and several times that while other test processes share the two cores.
STARTUP_S = 60.0

#: The runs' worker wait (s): short to keep the file fast, long next to a poll (0.5 s).
WAIT_S = 2.0


def campaign(n: int) -> Campaign:
    """``n`` modes cases (0.1 s each), each with its own key (a flight time apiece)."""
    return Campaign("t", tuple(make_case(f"modes at {t} s", "modes", config="flight",
                                         time=float(t), n_modes=4) for t in range(n)))


def stored(c: Campaign, store: Path) -> set[str]:
    """The names of the cases of ``c`` with a record in ``store``."""
    version = package_version()
    return {x.name for x in c.cases
            if read_record(store, case_key(x, c.vehicle, version), x) is not None}


def after_first_record(store: Path, action) -> list[int]:
    """Call ``action`` (in a thread) as soon as ``store`` holds a record, so that it
    strikes with most cases outstanding; returns a list that then gets the number of
    records stored when it struck. Gives up waiting after HANG_S."""
    struck: list[int] = []

    def watch():
        end = time.monotonic() + HANG_S
        while not list(store.glob("*.json")) and time.monotonic() < end:
            time.sleep(0.01)
        struck.append(len(list(store.glob("*.json"))))
        action()

    threading.Thread(target=watch, daemon=True).start()
    return struck


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def scheduler_address(file: Path, scheduler: subprocess.Popen) -> str:
    """The address the scheduler writes to ``file`` once it listens (within STARTUP_S)."""
    end = time.monotonic() + STARTUP_S
    while time.monotonic() < end and scheduler.poll() is None:
        try:
            return json.loads(file.read_text())["address"]
        except (OSError, ValueError, KeyError):  # not written yet, or half written
            time.sleep(0.1)
    raise RuntimeError(f"no dask scheduler started: see {file.parent}/dask_scheduler.log")


@pytest.fixture
def dask_processes(tmp_path):
    """A `dask scheduler` process and one `dask worker` process without a nanny (so a
    killed worker is not replaced): ``(address, scheduler, worker)``."""
    file = tmp_path / "scheduler.json"
    procs = []

    def start(name, *args):
        with open(tmp_path / f"{name}.log", "w") as log:  # a pipe nobody reads could fill
            procs.append(subprocess.Popen([sys.executable, "-m", f"distributed.cli.{name}",
                                           *args], stdout=log, stderr=subprocess.STDOUT))
        return procs[-1]

    try:
        # the worker waits for the scheduler's file: both start (import) at once
        scheduler = start("dask_scheduler", "--scheduler-file", str(file), "--host",
                          "127.0.0.1", "--port", "0", "--no-dashboard")
        worker = start("dask_worker", "--scheduler-file", str(file), "--no-nanny",
                       "--nthreads", "1", "--host", "127.0.0.1", "--no-dashboard",
                       "--preload", "loads.campaign.runner")  # imported meanwhile
        address = scheduler_address(file, scheduler)
        with distributed.Client(address, timeout=STARTUP_S) as client:
            client.wait_for_workers(1, timeout=STARTUP_S)
        yield address, scheduler, worker
    finally:
        for p in procs:
            p.kill()
            p.wait(timeout=STARTUP_S)


def lost_run(c, store, address):
    """Run ``c`` on ``address`` until the cluster is lost: the ClusterLost, raised within
    the wait (no hang), and the names of the cases stored; the cases not done are
    exactly the others."""
    t0 = time.monotonic()
    with pytest.raises(ClusterLost) as info:
        run_campaign(c, store, scheduler=address, progress=False, worker_wait_s=WAIT_S)
    assert time.monotonic() - t0 < WAIT_S + HANG_S
    err, finished = info.value, stored(c, store)
    assert finished and err.not_done
    assert set(err.not_done) == {x.name for x in c.cases} - finished
    return err, finished


def test_a_killed_worker_not_replaced_stops_the_run_and_a_rerun_resumes(tmp_path,
                                                                          dask_processes):
    address, _, worker = dask_processes
    c, store = campaign(12), tmp_path / "store"
    after_first_record(store, worker.kill)  # SIGKILL
    err, finished = lost_run(c, store, address)
    message = str(err)
    assert "\n" not in message
    assert f"{address} has had no worker for 2 s" in message
    assert f"{len(err.not_done)} of 12 cases not done ('{err.not_done[0]}'" in message
    assert f"the {len(finished)} finished " in message and message.endswith("run again to resume)")
    again = run_campaign(c, store, progress=False)  # serial: computes the rest only
    assert sorted(again.computed) == sorted(err.not_done) and again.failed == ()


def test_an_unreachable_scheduler_is_a_one_line_error(tmp_path):
    address = f"tcp://127.0.0.1:{free_port()}"  # nothing listens there
    c = campaign(3)
    with pytest.raises(ClusterLost) as info:
        run_campaign(c, tmp_path / "store", scheduler=address, progress=False,
                     worker_wait_s=WAIT_S)
    assert info.value.not_done == tuple(x.name for x in c.cases)
    assert str(info.value) == (
        f"could not connect to the Dask scheduler at {address} within 2 s: 3 of 3 cases "
        "not done ('modes at 0 s', 'modes at 1 s', 'modes at 2 s'; run again to resume)")
    proc = subprocess.run(  # the CLI: a line on stderr, exit 1
        [sys.executable, "-m", "loads.cli", "campaign", "--scheduler", address,
         "--worker-wait", str(WAIT_S), "--out", str(tmp_path / "out")],
        capture_output=True, text=True, timeout=WAIT_S + HANG_S)
    assert proc.returncode == 1, proc.stderr
    assert proc.stderr.startswith("error: could not connect to the Dask scheduler at ")
    assert proc.stderr.count("\n") == 1, proc.stderr


def test_a_lost_scheduler_names_the_cases_not_done(tmp_path, dask_processes):
    address, scheduler, _ = dask_processes
    c, store = campaign(12), tmp_path / "store"
    after_first_record(store, scheduler.kill)  # SIGKILL
    err, finished = lost_run(c, store, address)
    assert str(err).startswith(f"lost the connection to the Dask scheduler at {address}: "
                               f"{len(err.not_done)} of 12 cases not done (")
    assert "\n" not in str(err)


@pytest.fixture(scope="module")
def nanny_client():
    """A client of a LocalCluster of one one-thread worker with a nanny, which restarts
    the worker when killed (shared: a worker takes seconds of CPU to import the
    package)."""
    with distributed.LocalCluster(n_workers=1, threads_per_worker=1, processes=True,
                                  dashboard_address=None) as cluster, \
            distributed.Client(cluster) as client:
        yield client


def crashing_on(name: str):
    """``execute``, except that the worker process dies on the case ``name`` (a closure,
    so it is pickled by value: the workers need not import this file)."""
    def run(case, vehicle, key=""):
        if case.name == name:
            os._exit(1)
        return execute(case, vehicle, key)
    return run


# the scheduler serves a dashboard-less HTTP endpoint on 8787, or another port if a
# cluster elsewhere on the machine has it: its warning says so, and nothing is wrong
@pytest.mark.filterwarnings("ignore:Port 8787 is already in use")
def test_a_worker_back_within_the_wait_lets_the_run_go_on(tmp_path, nanny_client):
    # the vehicle, scattered to the worker, died with it: the run sends it again to the
    # restarted worker and resubmits the cases not done
    client, c, store = nanny_client, campaign(12), tmp_path / "store"
    client.wait_for_workers(1, timeout=STARTUP_S)
    pids = list(client.run(os.getpid).values())
    struck = after_first_record(store, lambda: [os.kill(p, signal.SIGKILL) for p in pids])
    # the wait: restarting a worker on a loaded machine takes seconds
    result = run_campaign(c, store, scheduler=client, progress=False, worker_wait_s=HANG_S)
    assert struck[0] < len(c.cases)  # the worker died mid-run
    assert not set(client.run(os.getpid).values()) & set(pids)  # and another took over
    assert sorted(result.computed) == sorted(x.name for x in c.cases)
    assert result.failed == ()
    assert client.status == "running"  # a Client passed in is left open


@pytest.mark.filterwarnings("ignore:Port 8787 is already in use")
def test_a_case_that_kills_its_workers_is_not_done_and_the_others_are(tmp_path,
                                                                       nanny_client,
                                                                       monkeypatch):
    # two workers: the other one keeps the vehicle (scattered to both) and runs the rest
    client, c, store = nanny_client, campaign(8), tmp_path / "store"
    client.cluster.scale(2)
    client.wait_for_workers(2, timeout=STARTUP_S)
    crash = c.cases[3].name
    monkeypatch.setattr(runner, "execute", crashing_on(crash))
    # distributed gives a task up once its workers died more often than this (3 by
    # default: each death a nanny restart of seconds); 0 gives it up at the first
    monkeypatch.setattr(client.cluster.scheduler, "allowed_failures", 0)
    with pytest.raises(ClusterLost) as info:
        run_campaign(c, store, scheduler=client, progress=False, worker_wait_s=HANG_S)
    err, finished = info.value, stored(c, store)
    # the tasks queued on the crashing one's worker are given up with it: how many is
    # the scheduler's choice (tasks that depend on scattered data are assigned up front,
    # not queued: 1 or 2 of 8 on an idle machine, 4 seen under load); the other
    # worker's cases are done
    assert crash in err.not_done and len(err.not_done) < len(c.cases)
    assert set(err.not_done) == {x.name for x in c.cases} - finished
    assert str(err).startswith("the Dask workers kept dying while running ")
    assert f"'{crash}'" in str(err) and "(distributed gave up: KilledWorker)" in str(err)
    assert "\n" not in str(err)
