"""Campaign runs sharing one store (issue 14, items 1 and 3): cases claimed so that two
runs compute each case once between them, stale claims and temporary files of dead runs
taken over or removed, and local pool workers that die with a SIGKILLed campaign."""

import json
import os
import signal
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import psutil

from loads.campaign import Campaign, case_key, make_case, run_campaign
from loads.campaign import store as store_module
from loads.vehicle import default_vehicle

ROOT = Path(__file__).resolve().parents[1]
VEHICLE = default_vehicle()

RUN = textwrap.dedent("""
    import json, sys, time
    from pathlib import Path
    from loads.campaign import Campaign, make_case, run_campaign
    from loads.vehicle import default_vehicle
    go, ready = Path(sys.argv[2]), Path(sys.argv[3])
    cases = tuple(make_case(f"modes {n}", "modes", config="launcher", n_modes=n)
                  for n in range(2, 10))
    campaign = Campaign("c", cases, default_vehicle())  # read before the start signal
    ready.touch()
    while not go.exists():  # both runs start computing at the same moment
        time.sleep(0.005)
    res = run_campaign(campaign, sys.argv[1], progress=False)
    print(json.dumps({"computed": res.computed, "reused": res.reused,
                      "pending": res.pending, "failed": res.failed}))
""")


def _python(*args: str, pipe: bool = True) -> subprocess.Popen:
    out = subprocess.PIPE if pipe else subprocess.DEVNULL  # orphans would hold a pipe open
    return subprocess.Popen([sys.executable, *args], cwd=ROOT, stdout=out, stderr=out,
                            text=True)


def _dead_pid() -> int:
    p = subprocess.Popen([sys.executable, "-c", "pass"])
    p.wait()
    return p.pid


def _alive(pid: int) -> bool:
    try:
        return psutil.Process(pid).status() != psutil.STATUS_ZOMBIE
    except psutil.NoSuchProcess:
        return False


def test_two_runs_on_one_store_compute_each_case_once(tmp_path):
    script, go, store = tmp_path / "run.py", tmp_path / "go", tmp_path / "store"
    script.write_text(RUN)
    ready = [tmp_path / f"ready{i}" for i in range(2)]
    runs = [_python(str(script), str(store), str(go), str(r)) for r in ready]
    # both imported with their vehicle read (seconds on a loaded machine), then the go
    # file releases them together
    t0 = time.monotonic()
    while not all(r.exists() for r in ready) and time.monotonic() - t0 < 120:
        time.sleep(0.05)
    go.touch()
    outs = []
    for p in runs:
        out, err = p.communicate(timeout=120)
        assert p.returncode == 0, err
        outs.append(json.loads(out.splitlines()[-1]))
    a, b = (set(o["computed"]) for o in outs)
    names = {f"modes {n}" for n in range(2, 10)}
    assert a.isdisjoint(b) and a | b == names
    assert a and b  # both worked: the cases were shared, not run one after the other
    for o, other in ((outs[0], b), (outs[1], a)):
        assert set(o["reused"]) == other and o["pending"] == [] and o["failed"] == []
    assert len(list(store.glob("*.json"))) == 8
    assert list(store.glob("*.claim")) == [] and list(store.glob("*.tmp")) == []


def _one_case():
    case = make_case("m", "modes", config="launcher", n_modes=2)
    return Campaign("c", (case,)), case_key(case, VEHICLE)


def _claim_file(store: Path, key: str, pid: int, start: float) -> Path:
    store.mkdir(parents=True, exist_ok=True)
    path = store / f"{key}.claim"
    path.write_text(json.dumps({"host": store_module._host(), "pid": pid, "start": start}))
    return path


def test_a_stale_claim_of_a_dead_pid_is_taken_over(tmp_path):
    campaign, key = _one_case()
    claim = _claim_file(tmp_path, key, _dead_pid(), time.time())
    res = run_campaign(campaign, tmp_path, progress=False, wait_s=0.0)
    assert res.computed == ("m",) and res.pending == () and res.records[0].ok
    assert not claim.exists()


def test_an_expired_claim_of_a_live_pid_is_taken_over(tmp_path):
    campaign, key = _one_case()
    _claim_file(tmp_path, key, os.getppid(), time.time() - store_module.CLAIM_EXPIRY_S - 1)
    assert run_campaign(campaign, tmp_path, progress=False).computed == ("m",)


def test_a_case_held_by_a_live_run_is_pending_not_failed(tmp_path):
    campaign, key = _one_case()
    holder = subprocess.Popen([sys.executable, "-c", "import time; time.sleep(30)"])
    try:
        claim = _claim_file(tmp_path, key, holder.pid, time.time())
        t0 = time.monotonic()
        res = run_campaign(campaign, tmp_path, progress=False, wait_s=0.6)
        assert time.monotonic() - t0 >= 0.6  # it waited for the other run's record
        assert res.computed == () and res.failed == () and res.pending == ("m",)
        assert res.records[0].status == "pending" and "another run" in res.records[0].error
        assert claim.exists() and not (tmp_path / f"{key}.json").exists()
        # the report says pending, not failed
        from loads.report.campaign import campaign_output

        out = campaign_output(res, tmp_path / "out")
        rows = out.tables[0].rows
        assert rows[0][-1].startswith("pending: being computed by another run")
        assert "1 still being computed by another run" in out.tables[0].caption
        assert out.data["pending"] == ["m"] and out.data["failed"] == []
    finally:
        holder.kill()
        holder.wait()
    # the holder is gone without writing the record: the next run computes the case
    assert run_campaign(campaign, tmp_path, progress=False).computed == ("m",)


def test_temporary_files_of_gone_writers_are_removed(tmp_path):
    campaign, key = _one_case()
    host = store_module._host()
    dead = tmp_path / f".{key}.{_dead_pid()}@{host}.abc.tmp"
    live = tmp_path / f".{key}.{os.getpid()}@{host}.def.tmp"
    old, young = tmp_path / f".{key}.old.tmp", tmp_path / f".{key}.young.tmp"
    for f in (dead, live, old, young):
        f.write_text("{")
    past = time.time() - store_module.CLAIM_EXPIRY_S - 10
    os.utime(old, (past, past))
    run_campaign(campaign, tmp_path, progress=False)
    assert not dead.exists() and not old.exists()
    assert live.exists() and young.exists()  # a writer that may still be writing


CAMPAIGN = """
[campaign]
name = "kill"
vehicle = "default"
units = "SI"

[[grid]]
analysis = "modes"
name = "modes {n_modes} at {time} s"
config = "flight"
n_modes = [2, 3, 4, 5, 6, 7]
time = [1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0, 10.0]
"""


def test_pool_workers_die_with_a_sigkilled_campaign(tmp_path):
    (tmp_path / "c.toml").write_text(CAMPAIGN)
    run = _python("-m", "loads.cli", "campaign", str(tmp_path / "c.toml"), "--json",
                  "--store", str(tmp_path / "s"), "--out", str(tmp_path / "o"),
                  "--workers", "2", pipe=False)
    workers: list[psutil.Process] = []
    try:
        parent = psutil.Process(run.pid)
        deadline = time.monotonic() + 60
        while len(workers) < 2 and time.monotonic() < deadline and run.poll() is None:
            workers = [c for c in parent.children()
                       if c.cmdline() == parent.cmdline()]  # not multiprocessing helpers
            time.sleep(0.05)
        assert len(workers) == 2, "the pool did not start"
        time.sleep(0.5)  # mid-run
        os.kill(run.pid, signal.SIGKILL)
        run.wait(timeout=10)
        deadline = time.monotonic() + 5
        while any(_alive(w.pid) for w in workers) and time.monotonic() < deadline:
            time.sleep(0.05)
        assert not any(_alive(w.pid) for w in workers)
    finally:
        run.kill()
        run.wait()
        for w in workers:  # left alive by a failure: psutil checks the pid is still theirs
            if _alive(w.pid) and w.is_running():
                w.kill()
