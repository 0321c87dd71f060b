"""ikbench.solvers.compile_groups: units that may compile at once share no numba function
beyond what their `after` units compiled before them (so two processes never write one cache
entry), the call graph that says so finds callees, the schedule runs each unit once, at once
where it may and after what it calls, and fails naming a function two units compiled at once,
the job compiles its units whatever its core count, and the test session's one compile
(compile_everything) leaves every kernel it warms in numba's cache."""

from __future__ import annotations

import os
import sys
import textwrap

import pytest

from ikbench.solvers import compile_groups as groups


def _ancestors(name: str) -> set[str]:
    seen, stack = set(), list(groups.UNITS[name].after)
    while stack:
        unit = stack.pop()
        if unit not in seen:
            seen.add(unit)
            stack += groups.UNITS[unit].after
    return seen


def test_units_that_may_run_at_once_share_no_function_beyond_what_compiles_before_them():
    names = list(groups.UNITS)
    assert set(groups.GROUPS) | set(groups.LEAGUE_GROUPS) == set(names)
    for k, name in enumerate(names):  # UNITS order starts each unit after what it names
        assert set(groups.UNITS[name].after) <= set(names[:k]), name
    reach = {name: groups.unit_functions(name) for name in names}
    own = {name: reach[name].difference(*(reach[a] for a in _ancestors(name))) for name in names}
    for k, a in enumerate(names):
        for b in names[k + 1 :]:
            if a in _ancestors(b) or b in _ancestors(a):
                continue
            assert not own[a] & own[b], (a, b, sorted(own[a] & own[b]))
    kin, peers = "ikbench.kinematics", "ikbench.solvers.peers"
    # what each unit is for (and the helpers their kernels call)
    assert {f"{kin}.dh_kernels.evaluate_population", f"{kin}.linalg_kernels._penalty",
            f"{kin}.linalg_kernels._residual",
            f"{kin}.chain_kernels._check_chain"} <= own["shared kernels"]  # fmt: skip
    assert own["chain population"] == {f"{kin}.chain_kernels.evaluate_population"} | {
        f for f in own["chain population"] if f.startswith(f"{kin}.linalg_kernels.")
    }  # fmt: skip
    lm = "ikbench.solvers.levenberg_marquardt"
    chain = reach["chain kernels"]
    assert {f"{kin}.chain_kernels.fk_jacobian", f"{kin}.measure_kernels.pose_measures",
            f"{lm}.solve_damped"} <= chain  # fmt: skip
    assert {"ikbench.solvers.pso._move", "ikbench.solvers.alo._ants",
            "ikbench.solvers._random.uniform", "ikbench.solvers._ga_matlab.breed_matlab_adaptive",
            "ikbench.solvers.base._track_best"} <= own["metaheuristics"]  # fmt: skip
    assert {f"{peers}._restarts.seed_rows_ok", f"{peers}._restarts.target_frame",
            "ikbench.solvers.batch_targets._target_codes"} <= own[groups.PEER_HELPERS]  # fmt: skip
    assert {f"{peers}.least_squares.compiled_lm", f"{peers}.least_squares.restart_run",
            f"{peers}.seed_library.library_seeds",
            "ikbench.solvers.batch._solve_all"} <= own["least squares"]  # fmt: skip
    assert {f"{peers}.analytic_floor.floor_call", "ikbench.solvers.analytic_batch._solve_all",
            f"{kin}.analytic_kernels.ur_solutions",
            f"{peers}.tracik.quaternion_xyzw"} <= own["closed forms"]  # fmt: skip


def test_a_unit_that_calls_another_units_kernel_without_naming_it_is_found():
    """The check above is not vacuous: the chain population's kernel calls the chain checks
    and the linear algebra of the shared kernels; without its `after` the two share them."""
    population = groups.unit_functions("chain population")
    shared = groups.unit_functions("shared kernels")
    assert {"ikbench.kinematics.chain_kernels._check_chain",
            "ikbench.kinematics.linalg_kernels._penalty"} <= population & shared  # fmt: skip


def test_the_call_graph_follows_globals_module_attributes_and_python_code(tmp_path, monkeypatch):
    """A kernel's callee named by a global or as a module attribute, and a kernel a module's
    Python function calls, are found; a kernel nobody names is not."""
    (tmp_path / "cg_leaf.py").write_text(
        textwrap.dedent("""
        from numba import njit

        @njit
        def leaf(x):
            return x + 1.0

        @njit
        def unused(x):
            return x
    """)
    )
    (tmp_path / "cg_mid.py").write_text(
        textwrap.dedent("""
        from numba import njit
        import cg_leaf

        @njit
        def mid(x):
            return cg_leaf.leaf(x) * 2.0
    """)
    )
    (tmp_path / "cg_top.py").write_text(
        textwrap.dedent("""
        from numba import njit
        from cg_mid import mid
        import cg_leaf

        def python_caller(x):
            return cg_leaf.unused(x)

        class Holder:
            def method(self, x):
                return mid(x)
    """)
    )
    monkeypatch.syspath_prepend(str(tmp_path))
    for name in ("cg_leaf", "cg_mid", "cg_top"):
        sys.modules.pop(name, None)
    assert groups.numba_functions(["cg_top"]) == {"cg_mid.mid", "cg_leaf.leaf", "cg_leaf.unused"}
    assert groups.numba_functions(["cg_mid"]) == {"cg_mid.mid", "cg_leaf.leaf"}


def test_compile_groups_runs_every_unit_once_in_order_or_at_once_after_what_it_calls(
    tmp_path, monkeypatch
):
    """One worker: every unit here, in order. Two: the first two (independent) in two other
    processes at the same time (each announces its start and waits for the other's), the third
    (after the first) only once the first has finished."""
    (tmp_path / "cg_units.py").write_text(
        textwrap.dedent(f"""
        import os, time
        FOLDER = {str(tmp_path)!r}

        def record(name, wait_for=None, after=None):
            if after:
                assert os.path.exists(os.path.join(FOLDER, after)), after + " not finished"
            open(os.path.join(FOLDER, name + ".started"), "w").close()
            other = os.path.join(FOLDER, str(wait_for) + ".started")
            deadline = time.time() + 120
            while wait_for and not os.path.exists(other) and time.time() < deadline:
                time.sleep(0.05)
            time.sleep(0.3)
            with open(os.path.join(FOLDER, name), "w") as fh:
                fh.write(f"{{os.getpid()}} {{bool(wait_for) and os.path.exists(other)}}")

        def alone_first():
            record("alone_first")

        def alone_second():
            record("alone_second", after="alone_first")

        def first():
            record("first", wait_for="second")

        def second():
            record("second", wait_for="first")

        def third():
            record("third", after="first")
    """)
    )
    monkeypatch.syspath_prepend(str(tmp_path))
    import cg_units

    def read(name):
        pid, saw = (tmp_path / name).read_text().split()
        return int(pid), saw == "True"

    Unit = groups.Unit
    alone = {"alone_first": Unit(cg_units.alone_first),
             "alone_second": Unit(cg_units.alone_second)}  # fmt: skip
    assert list(groups.compile_groups(1, alone)) == ["alone_first", "alone_second"]
    assert read("alone_first")[0] == read("alone_second")[0] == os.getpid()
    units = {"first": Unit(cg_units.first), "second": Unit(cg_units.second),
             "third": Unit(cg_units.third, after=("first",))}  # fmt: skip
    seconds = groups.compile_groups(2, units)
    assert set(seconds) == {"first", "second", "third"} and list(seconds)[-1] == "third"
    (pid1, saw1), (pid2, saw2), (pid3, _) = read("first"), read("second"), read("third")
    assert saw1 and saw2 and len({os.getpid(), pid1, pid2, pid3}) == 4


def test_two_units_compiling_one_function_at_once_is_an_error_naming_it(tmp_path, monkeypatch):
    """Two units that compile the same cached numba function while both run (the hazard the
    safety check rules out) fail the schedule, naming the units and the function. Each has a
    cache directory of its own, so that both compile it whichever comes first, and each waits
    for the other's compile before it ends, so that their runs overlap."""
    (tmp_path / "cg_shared_kernel.py").write_text(
        "from numba import njit\n\n\n@njit(cache=True)\ndef twice(x):\n    return x + 1.0\n"
    )
    (tmp_path / "cg_clash.py").write_text(
        textwrap.dedent(f"""
        import os, time
        import numba
        FOLDER = {str(tmp_path)!r}

        def _both(name, other):
            numba.config.CACHE_DIR = os.path.join(FOLDER, "cache-" + name)
            import cg_shared_kernel
            cg_shared_kernel.twice(1.0)
            open(os.path.join(FOLDER, name), "w").close()
            deadline = time.time() + 120
            while not os.path.exists(os.path.join(FOLDER, other)) and time.time() < deadline:
                time.sleep(0.05)

        def one():
            _both("one", "two")

        def two():
            _both("two", "one")
    """)
    )
    monkeypatch.syspath_prepend(str(tmp_path))
    import cg_clash

    units = {"one": groups.Unit(cg_clash.one), "two": groups.Unit(cg_clash.two)}
    with pytest.raises(RuntimeError, match=r"units 'one' and 'two' both compiled "
                       r"\['cg_shared_kernel.twice'\] at once"):  # fmt: skip
        groups.compile_groups(2, units)
    # one after the other (the second `after` the first), the same two compiles are no clash
    for marker in ("one", "two"):
        (tmp_path / marker).unlink()
    (tmp_path / "cg_apart.py").write_text(
        textwrap.dedent(f"""
        import os
        import numba
        FOLDER = {str(tmp_path)!r}

        def _alone(name):
            numba.config.CACHE_DIR = os.path.join(FOLDER, "apart-" + name)
            import cg_shared_kernel
            cg_shared_kernel.twice(1.0)

        def first():
            _alone("first")

        def second():
            _alone("second")
    """)
    )
    import cg_apart

    apart = {"first": groups.Unit(cg_apart.first),
             "second": groups.Unit(cg_apart.second, after=("first",))}  # fmt: skip
    assert set(groups.compile_groups(2, apart)) == {"first", "second"}
    assert (tmp_path / "apart-first").is_dir() and (tmp_path / "apart-second").is_dir()


def test_the_compile_job_holds_the_lock_and_passes_its_threads(tmp_path, monkeypatch):
    """The compile rule (compile_groups.run): the groups are compiled in as many processes as
    the job's threads, under the warm-up lock, then the flag file names the numba version and
    each group's time."""
    import numba

    from ikbench.solvers import compile_groups, warmup

    seen = []

    def fake(workers):
        seen.append((workers, warmup._LOCK_DEPTH[0]))
        return {"shared kernels": 1.5, "metaheuristics": 0.25}

    monkeypatch.setattr(compile_groups, "compile_groups", fake)
    flag = tmp_path / "numba.txt"
    compile_groups.run({}, {}, {"flag": str(flag)}, threads=2)
    assert seen == [(2, 1)]
    text = flag.read_text()
    assert text.startswith(f"numba {numba.__version__}; warm-up ")
    assert "(shared kernels 1.50 s, metaheuristics 0.25 s; 2 at once)" in text


def test_a_failing_group_in_the_other_process_is_an_error_naming_it(tmp_path, monkeypatch):
    (tmp_path / "cg_broken.py").write_text(
        "def fine():\n    pass\n\n\ndef broken():\n    raise ValueError('planted failure')\n"
    )
    monkeypatch.syspath_prepend(str(tmp_path))
    import cg_broken

    with pytest.raises(RuntimeError, match=r"compiling group broken failed:(.|\n)*planted failure"):
        groups.compile_groups(
            2, {"fine": groups.Unit(cg_broken.fine), "broken": groups.Unit(cg_broken.broken)}
        )


_CACHED_CHILD = """
import json, sys
from numba.core.registry import CPUDispatcher
from ikbench.solvers.compile_groups import compile_everything
compile_everything(1)
kernels = {f"{m.__name__}.{name}": d for m in list(sys.modules.values())
           if getattr(m, "__name__", "").startswith("ikbench.")
           for name, d in vars(m).items() if isinstance(d, CPUDispatcher)}
print(json.dumps({"hits": sorted(k for k, d in kernels.items() if d.stats.cache_hits),
                  "misses": sorted(k for k, d in kernels.items() if d.stats.cache_misses)}))
"""


def test_the_test_sessions_compile_leaves_every_warmed_kernel_in_the_cache(tmp_path_factory):
    """tests/shared_checkout.compile_package compiles the package once per session before its
    snapshot is copied: warming every kernel again from the snapshot (compile_everything,
    groups and league) in a fresh interpreter loads each one and compiles none."""
    import json
    import subprocess

    from shared_checkout import jobs_environment, package_snapshot

    src = package_snapshot(tmp_path_factory)
    proc = subprocess.run([sys.executable, "-c", _CACHED_CHILD], env=jobs_environment(src),
                          capture_output=True, text=True, timeout=600)  # fmt: skip
    assert proc.returncode == 0, proc.stderr[-3000:]
    kernels = json.loads(proc.stdout.strip().splitlines()[-1])
    assert kernels["misses"] == []
    expected = {"ikbench.solvers.peers.least_squares.restart_attempt",
                "ikbench.solvers.peers.analytic_floor.floor_call",
                "ikbench.solvers.batch._solve_all", "ikbench.solvers.pso._move",
                "ikbench.kinematics.chain_kernels.evaluate_population"}  # fmt: skip
    assert expected <= set(kernels["hits"])
