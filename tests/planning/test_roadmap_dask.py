"""The 4-bRRPS roadmap build (thesis 000 sec. 3.4.1, Alg. 3.2; issue #6 item 4) on a Dask cluster.

A two-worker ``distributed.LocalCluster`` is started in the test process, listening on TCP
so that every task and result is pickled on its way (as on a real cluster); the build sent
to it through ``parakin roadmap --scheduler ADDR`` must equal the serial build of the same
seed, edge for edge.
"""

from __future__ import annotations

import json
import pickle
import socket
import sys
import threading

import numpy as np
import pytest
from typer.testing import CliRunner

import distributed  # the test extra installs dask[distributed]: these tests are never skipped

from parakin.cli.main import app
from parakin.model.errors import InputError
from parakin.parallel import LOCAL, DaskExecutor, SerialExecutor, dask_executor
from parakin.planning import roadmap as RM
from parakin.robots import load_robot

runner = CliRunner()
SAMPLES, SEED = 3, 3
FIELDS = ("pairs", "sequence", "cost", "via_position", "via_quaternion", "flags")


@pytest.fixture(scope="module")
def cluster():
    # Threads start in well under a second (processes take ~10 s here); TCP still pickles every task.
    with distributed.LocalCluster(n_workers=2, processes=False, threads_per_worker=1, protocol="tcp",
                                  host="127.0.0.1", dashboard_address=":0") as c:
        yield c


@pytest.fixture(scope="module")
def robot():
    return load_robot("4brrps")


def _square(x):
    return x * x


def _fail_on_three(x):
    if x == 3:
        raise RuntimeError("item 3 failed")
    return x


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def _assert_same(a: RM.Connections, b: RM.Connections) -> None:
    for k in ("pairs", "sequence", "flags"):
        np.testing.assert_array_equal(getattr(a, k), getattr(b, k), err_msg=k)
    for k in ("cost", "via_position", "via_quaternion"):
        np.testing.assert_allclose(getattr(a, k), getattr(b, k), rtol=0, atol=1e-12, err_msg=k)


def test_executor_yields_in_input_order_and_raises_at_place(cluster):
    """Results in input order (the progress bar counts them), a task's exception raised at its place."""
    with DaskExecutor.connect(cluster.scheduler_address, timeout=5) as ex:
        assert ex.workers == 2
        assert list(ex.map(_square, range(7))) == [x * x for x in range(7)]
        got = []
        with pytest.raises(RuntimeError, match="item 3 failed"):
            for value in ex.map(_fail_on_three, range(6)):
                got.append(value)
        assert got == [0, 1, 2]
        # Tuples reach the function as they are (a tuple led by a callable is not taken for a task).
        assert list(ex.map(repr, [(len, "ab")])) == [repr((len, "ab"))]
        # Items really are pickled on their way (an unpicklable one fails), as on a remote cluster.
        with pytest.raises(Exception, match="pickle|serialize"):
            list(ex.map(repr, [threading.Lock()]))


def test_connection_jobs_pickle(robot):
    """The robot model and a chunk of connection work survive pickling (they cross to the workers)."""
    back = pickle.loads(pickle.dumps(robot))
    nodes = RM.sample_poses(robot, 3, np.random.default_rng(0))
    pairs = RM.neighbour_pairs(nodes)
    job = (robot, pairs, nodes.position[pairs[:, 0]], nodes.rotation[pairs[:, 0]],
           nodes.position[pairs[:, 1]], nodes.rotation[pairs[:, 1]], 4)
    a = RM._connect_chunk(job)
    b = pickle.loads(pickle.dumps(RM._connect_chunk((back, *job[1:]))))
    _assert_same(a, b)


def test_cli_build_on_cluster_equals_serial(cluster, robot, tmp_path):
    """``parakin roadmap --scheduler ADDR`` gives the serial build of the same seed (the library's, with
    the CLI's defaults): same nodes, same edges and locking sequences, costs and via poses within 1e-12,
    same Table 3.2 statistics."""
    path = tmp_path / "dask.npz"
    result = runner.invoke(app, ["roadmap", "4brrps", "--samples", str(SAMPLES), "--seed", str(SEED),
                                 "--scheduler", cluster.scheduler_address, "-o", str(path), "--json"])
    assert result.exit_code == 0, (result.stdout, result.stderr)
    payload, dask = json.loads(result.stdout), RM.Roadmap.load(path)
    serial = RM.build_roadmap(robot, SAMPLES, seed=SEED, executor=SerialExecutor())
    assert payload["scheduler"] == cluster.scheduler_address and payload["workers"] == 2
    assert payload["statistics"] == serial.statistics() == dask.statistics()
    assert dask.options == serial.options
    np.testing.assert_allclose(dask.nodes.position, serial.nodes.position, rtol=0, atol=1e-12)
    np.testing.assert_array_equal(dask.intermediate_of, serial.intermediate_of)
    _assert_same(dask.direct, serial.direct)
    _assert_same(dask.bridged, serial.bridged)
    e_dask, e_serial = dask.edges(), serial.edges()
    assert len(e_serial.pairs) > 0, "the small roadmap has no edge to compare"
    _assert_same(e_dask, e_serial)


def test_connect_reports_progress_on_cluster(cluster, robot):
    """``connect`` on a DaskExecutor, one pair per task: progress advances one pair at a time to the
    total, and the results equal one serial batch."""
    nodes = RM.sample_poses(robot, SAMPLES, np.random.default_rng(SEED))
    pairs = RM.neighbour_pairs(nodes)
    calls = []
    with DaskExecutor.connect(cluster.scheduler_address) as ex:
        got = RM.connect(robot, nodes, pairs, steps=6, chunk=1, executor=ex,
                         progress=lambda d, t: calls.append((d, t)))
    _assert_same(got, RM.connect(robot, nodes, pairs, steps=6))
    assert calls == [(k + 1, len(pairs)) for k in range(len(pairs))]


def test_unreachable_scheduler_exits_2_naming_the_option():
    """No scheduler at the address: exit 2 within the timeout, a message naming --scheduler, no traceback."""
    address = f"tcp://127.0.0.1:{_free_port()}"
    result = runner.invoke(app, ["roadmap", "4brrps", "--samples", "3", "--scheduler", address,
                                 "--scheduler-timeout", "0.5", "--json"])
    assert result.exit_code == 2
    text = " ".join(result.stderr.split())
    assert "--scheduler" in text and address in text and "cannot reach" in text
    assert "Traceback" not in result.stderr and result.stdout == ""
    bad = runner.invoke(app, ["roadmap", "4brrps", "--samples", "3", "--scheduler", "xyz://nowhere"])
    assert bad.exit_code == 2 and "--scheduler" in bad.stderr


def test_scheduler_without_workers_is_an_input_error():
    """A scheduler that answers but has no worker would never run the build: an InputError after the timeout."""
    with distributed.LocalCluster(n_workers=0, processes=False, protocol="tcp", host="127.0.0.1",
                                  dashboard_address=":0") as empty:
        with pytest.raises(InputError, match="no worker"):
            DaskExecutor.connect(empty.scheduler_address, timeout=0.5)


def test_workers_with_a_remote_scheduler_is_an_input_error():
    result = runner.invoke(app, ["roadmap", "4brrps", "--samples", "3", "--scheduler", "tcp://127.0.0.1:1",
                                 "--workers", "2"])
    assert result.exit_code == 2 and "--workers" in result.stderr


def test_missing_dask_names_the_extra(monkeypatch):
    """Without distributed installed, asking for a cluster says to install parakin[dask]."""
    monkeypatch.setitem(sys.modules, "distributed", None)  # makes ``import distributed`` fail
    with pytest.raises(InputError, match=r"parakin\[dask\]"):
        dask_executor("tcp://127.0.0.1:1", timeout=0.5)
    result = runner.invoke(app, ["roadmap", "4brrps", "--samples", "3", "--scheduler", LOCAL])
    assert result.exit_code == 2 and "--scheduler" in result.stderr and "parakin[dask]" in result.stderr


def test_local_cluster_executor():
    """``DaskExecutor.local`` starts and owns its cluster (threads here for speed; the CLI uses processes)."""
    with DaskExecutor.local(2, processes=False) as ex:
        assert ex.workers == 2 and "local" in repr(ex)
        assert list(ex.map(_square, [3, 1, 2])) == [9, 1, 4]
    with pytest.raises(InputError, match="workers"):
        DaskExecutor.local(0)
