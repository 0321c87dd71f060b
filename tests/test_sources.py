"""ikbench.pipeline.code_inputs: a job's code inputs are the import closure of the module of its
rule's job (plus the modules of the solvers it names, and the templates and data its modules
name), without skip lists, memoised."""

from __future__ import annotations

import ast
import hashlib
import inspect
import json
import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from ikbench.pipeline import code_inputs as iksrc
from ikbench.pipeline.rules import RULES, Rule

PACKAGE = iksrc.package_dir()
PAPER_SOLVERS = ["PSO", "GWO", "GA", "JADE", "ALO"]


def _rel(paths, root: Path = PACKAGE) -> set[str]:
    return {Path(p).resolve().relative_to(root.resolve()).as_posix() for p in paths}


# ---------------------------------------------------------------------------- real jobs
# every job runs through ikbench.pipeline.entry, which reads the rule table
JOB_ENTRY = {"__init__.py", "pipeline/__init__.py", "pipeline/entry.py", "pipeline/rules.py"}
STORAGE = {"storage/__init__.py", "storage/atomic.py", "storage/digests.py",
           "storage/parquet_read.py", "storage/records.py", "untrusted.py"}  # fmt: skip
EXPECTED = {
    ("gather", ()): JOB_ENTRY | STORAGE | {"paper/__init__.py", "paper/gather.py"},
    ("report_pdf", ()): JOB_ENTRY | {"rendering/__init__.py", "rendering/latex.py"},
    ("montecarlo", ("PSO",)): JOB_ENTRY
    | STORAGE
    | {
        "kinematics/__init__.py",
        "kinematics/analytic.py",
        "kinematics/analytic_kernels.py",
        "kinematics/angles.py",
        "kinematics/chain.py",
        "kinematics/chain_kernels.py",
        "kinematics/dh_kernels.py",
        "kinematics/linalg_kernels.py",
        "kinematics/measure_kernels.py",
        "kinematics/objective.py",
        "kinematics/pose.py",
        "kinematics/pose_error.py",
        "kinematics/robot.py",
        "kinematics/robots.py",
        "kinematics/units.py",
        "kinematics/urdf_joints.py",
        "kinematics/urdf_load.py",
        "kinematics/urdf_write.py",
        "kinematics/urdf_xml.py",
        "kinematics/xacro_child.py",
        "kinematics/xacro_expand.py",
        "paper/__init__.py",
        "paper/montecarlo.py",
        "paper/pose_sets.py",
        "paper/redundancy.py",
        "solvers/__init__.py",
        "solvers/base.py",
        "solvers/registry.py",
        "solvers/hyperparameters.py",
        "solvers/plugins.py",
        "solvers/_random.py",
        "solvers/_bounds.py",
        "solvers/pso.py",
        "solvers/seeding.py",
        "solvers/warmup.py",
        "storage/content_memo.py",
    },  # fmt: skip
}


@pytest.mark.parametrize("job, solvers", sorted(EXPECTED))
def test_job_sources_are_exactly_the_files_it_runs(job, solvers):
    assert _rel(iksrc.job_sources(job, solvers)) == EXPECTED[(job, solvers)]


def test_a_solver_job_depends_on_its_solver_alone():
    ga = _rel(iksrc.job_sources("montecarlo", ["GA"]))
    pso = _rel(iksrc.job_sources("montecarlo", ["PSO"]))
    assert ga ^ pso == {"solvers/ga.py", "solvers/_ga_matlab.py", "solvers/_order.py",
                        "solvers/pso.py"}  # fmt: skip
    hybrid = _rel(iksrc.job_sources("montecarlo", ["PSO+LM"]))
    assert hybrid - pso == {"solvers/hybrid.py", "solvers/lm.py", "solvers/levenberg_marquardt.py"}
    assert {"solvers/lm.py", "solvers/levenberg_marquardt.py"} <= _rel(
        iksrc.job_sources("montecarlo", ["LM"])
    )
    assert {"solvers/alo.py", "solvers/_walks.py"} <= _rel(iksrc.job_sources("montecarlo", ["ALO"]))
    tune = _rel(iksrc.job_sources("tune", ["GA"]))  # the wrapper PSO is imported statically
    assert {"paper/tuning.py", "solvers/ga.py", "solvers/pso.py"} <= tune
    assert (
        not {
            "solvers/gwo.py",
            "solvers/hybrid.py",
            "solvers/levenberg_marquardt.py",
            "paper/montecarlo.py",
        }
        & tune
    )


def test_report_depends_on_every_solver_it_documents_and_its_templates():
    report = _rel(iksrc.job_sources("report", PAPER_SOLVERS))
    assert {f"solvers/{s.lower()}.py" for s in PAPER_SOLVERS} <= report
    assert {
        "report/methods.py",
        "rendering/templates/report.html.j2",
        "data/paper.yaml",
    } <= report
    assert "rendering/templates/studies.html.j2" not in report
    templates = {"report.html.j2", "report.tex.j2", "discrepancy_link.html.j2",
                 "discrepancy_link.tex.j2", "methods.txt.j2", "findings.txt.j2"}  # fmt: skip
    assert {f"rendering/templates/{t}" for t in templates} <= report
    tables = _rel(iksrc.job_sources("tables"))
    assert {
        "report/tables/table_registry.py",
        "report/tables/ranking.py",
        "rendering/formatting.py",
        "data/paper.yaml",
    } <= tables
    assert not {p for p in tables if p.startswith(("solvers/", "discrepancy/", "league/"))}


def test_discrepancy_jobs_do_not_depend_on_the_table_builders():
    jobs = ("discrepancy_heldout", "discrepancy_score", "discrepancy_calibration",
            "discrepancy_figure")  # fmt: skip
    for job in jobs:
        files = _rel(iksrc.job_sources(job))
        assert "data/paper.yaml" in files
        assert not {p for p in files if p.startswith("report/tables/")}


SOLVER_OF = {"montecarlo": "JADE+LM", "tune": "GA", "trajectory": "LM", "league_shard": "TRAC-IK",
             "league_throughput": "TRAC-IK"}  # fmt: skip


# One interpreter imports the libraries the jobs share (no ikbench module), then forks a child
# per job: each child starts from that state, so the ikbench modules it holds after importing
# the job's module are exactly those the job loads (~8x cheaper than a fresh interpreter each).
_FORKING_PROBE = """
import json, os, sys
import numpy, pandas, pyarrow.parquet, scipy.stats, numba, yaml, jinja2
assert not [n for n in sys.modules if n == 'ikbench' or n.startswith('ikbench.')]
for job, solver in json.loads(sys.argv[1]):
    read, write = os.pipe()
    pid = os.fork()
    if pid == 0:
        os.close(read)
        from ikbench.pipeline import entry
        entry.job_function(job)
        if solver:
            from ikbench.solvers.registry import get_solver
            get_solver(solver)
        files = sorted(getattr(m, '__file__', None) or '' for n, m in list(sys.modules.items())
                       if n == 'ikbench' or n.startswith('ikbench.'))
        with os.fdopen(write, 'w') as out:
            json.dump(files, out)
        os._exit(0)
    os.close(write)
    with os.fdopen(read) as got:
        text = got.read()
    _, status = os.waitpid(pid, 0)
    if status != 0 or not text:
        sys.exit(f'the probe of job {job} failed (status {status})')
    print(json.dumps([job, json.loads(text)]))
"""


def test_every_module_a_job_loads_is_in_its_sources():
    """Independently of the static analysis: the ikbench modules an interpreter holds after
    importing the module of each rule's job (and looking up its solver) are among the job's
    sources (one forked child per job of an interpreter that has imported no ikbench module)."""
    jobs = [(job, SOLVER_OF.get(job, "")) for job in sorted(RULES)]
    probe = [sys.executable, "-c", _FORKING_PROBE, json.dumps(jobs)]
    out = subprocess.run(probe, capture_output=True, text=True, check=True, timeout=600).stdout
    probed = dict(json.loads(line) for line in out.splitlines())
    assert sorted(probed) == sorted(RULES)
    for job, solver in jobs:
        loaded = _rel(f for f in probed[job] if f)
        assert "pipeline/entry.py" in loaded and len(loaded) > 3, (job, loaded)
        sources = _rel(iksrc.job_sources(job, [solver] if solver else []))
        assert loaded <= sources, (job, loaded - sources)


def test_no_skip_lists():
    assert list(inspect.signature(iksrc.job_sources).parameters) == ["job", "solvers", "root"]
    assert list(inspect.signature(iksrc.python_sources).parameters) == ["roots", "root"]
    assert not [name for name in vars(iksrc) if "SKIP" in name.upper() or "OPAQUE" in name.upper()]


def test_unknown_job_or_solver_is_a_clear_error():
    with pytest.raises(ValueError, match=r"rule 'nope' is not in the rule table"):
        iksrc.job_sources("nope")
    with pytest.raises(ValueError, match="unknown solver 'NOPE'"):
        iksrc.job_sources("montecarlo", ["NOPE"])


# ---------------------------------------------------------------------------- synthetic package
def _package(root: Path, files: dict[str, str]) -> Path:
    for name, text in files.items():
        path = root / "ikbench" / name
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(text, encoding="utf-8")
    return root / "ikbench"


@pytest.fixture
def synthetic_rules(monkeypatch):
    """Rules "a" and "other" of the synthetic package, whose jobs live in jobs/a.py and
    jobs/other.py."""
    monkeypatch.setattr(iksrc, "RULES", {"a": Rule("ikbench.jobs.a:run"),
                                         "other": Rule("ikbench.jobs.other:run")})  # fmt: skip


SYNTHETIC = {
    "__init__.py": "",
    "jobs/__init__.py": "",
    "pipeline/entry.py": "import logging\n",
    "jobs/a.py": "from ikbench import b\n",
    "jobs/other.py": "from ikbench.c import helper\n",
    "b.py": "def f():\n    from ikbench.c import helper  # lazy: inside a function\n",
    "c.py": "from . import b  # a cycle b -> c -> b\nTEMPLATES = ('page.html.j2',)\n"
    "DATA_FILES = ('values.yaml',)\nNOT_DECLARED = 'unused.html.j2'\ndef helper():\n    pass\n",
    "d.py": "import ikbench.b\n",  # imported by nobody
    "e.py": "import importlib\nimportlib.import_module('ikbench.d')  # not an import statement\n",
    "rendering/templates/page.html.j2": "{% include 'part.html.j2' %}\n",
    "rendering/templates/part.html.j2": "part\n",
    "rendering/templates/unused.html.j2": "\n",
    "data/values.yaml": "x: 1\n",
    "data/other.yaml": "y: 2\n",
}


def test_closure_follows_cycles_and_lazy_imports_of_a_synthetic_package(tmp_path, synthetic_rules):
    root = _package(tmp_path, SYNTHETIC)
    files = _rel(iksrc.job_sources("a", root=root), root)
    assert files == {"__init__.py", "jobs/__init__.py", "pipeline/entry.py", "jobs/a.py", "b.py",
                     "c.py", "rendering/templates/page.html.j2",
                     "rendering/templates/part.html.j2", "data/values.yaml"}  # fmt: skip
    assert _rel(iksrc.python_sources(["ikbench.e"], root), root) == {"__init__.py", "e.py"}


def test_a_declaration_must_be_a_literal_tuple_of_existing_files(tmp_path, synthetic_rules):
    broken = {**SYNTHETIC, "c.py": "NAME = 'page.html.j2'\nTEMPLATES = (NAME,)\n"}
    root = _package(tmp_path / "literal", broken)
    with pytest.raises(ValueError, match=r"c\.py: TEMPLATES must be a literal tuple"):
        iksrc.job_sources("other", root=root)
    missing = {**SYNTHETIC, "c.py": "DATA_FILES = ('gone.yaml',)\n"}
    root = _package(tmp_path / "missing", missing)
    with pytest.raises(ValueError, match=r"DATA_FILES names files that do not exist: \['gone"):
        iksrc.job_sources("other", root=root)


def test_every_template_a_module_names_is_declared_by_that_module():
    """A .j2 name written anywhere in a module's code (get_template arguments, format tables)
    is in that module's TEMPLATES, so no template reaches a job without being its input."""
    for path in sorted(PACKAGE.rglob("*.py")):
        tree = ast.parse(path.read_text(encoding="utf-8"))
        docstrings = {id(n.body[0].value) for n in ast.walk(tree)
                      if isinstance(n, ast.Module | ast.FunctionDef | ast.ClassDef) and n.body
                      and isinstance(n.body[0], ast.Expr)}  # fmt: skip
        named = {node.value for node in ast.walk(tree)
                 if isinstance(node, ast.Constant) and isinstance(node.value, str)
                 and node.value.endswith(".j2") and id(node) not in docstrings}  # fmt: skip
        assert named <= set(iksrc.declared_files(path)["TEMPLATES"]), path


def test_each_module_is_parsed_once_and_each_job_computed_once(
    tmp_path, synthetic_rules, monkeypatch, parsed_files
):
    """Within one process, with a memo that knows none of the files (a warm memo parses
    nothing: tests/test_source_facts.py)."""
    monkeypatch.setenv("IKBENCH_SOURCE_MEMO", str(tmp_path / "memo.json"))
    root = _package(tmp_path / "pkg", SYNTHETIC)
    first = iksrc.job_sources("a", root=root)
    # the two empty __init__.py files have the same bytes, so one parse serves both
    assert sorted(parsed_files) == ["__init__.py", "a.py", "b.py", "c.py", "entry.py"]
    with monkeypatch.context() as no_reads:
        for read in ("read_text", "read_bytes"):
            no_reads.setattr(Path, read, lambda *a, **k: pytest.fail("a file was read again"))
        assert iksrc.job_sources("a", root=root) == first
    parsed_files.clear()
    iksrc.job_sources("other", root=root)  # shares b, c and the package files with "a"
    assert parsed_files == ["other.py"]


# ---------------------------------------------------------------------------- code digests
def _code(job: str, root: Path) -> str:
    """job_code of ``job`` in the package at ``root``, every file read afresh."""
    from ikbench.pipeline import code_fingerprints as fp

    fp.forget_digests()
    return fp.job_code(job, root=root)


def test_a_jobs_code_digest_changes_with_code_not_with_docstrings_or_comments(
    tmp_path, synthetic_rules
):
    """A rule's params.code: editing a docstring or a comment of a module in the job's closure
    leaves it alone, a code edit in it changes it, as does an edit of a template it includes;
    an edit outside the closure does not; a copy of the package elsewhere has the same."""
    prose = {**SYNTHETIC, "b.py": '"""B."""\n\ndef f():\n    """Doc."""\n'
             "    from ikbench.c import helper  # lazy\n    return helper\n"}  # fmt: skip
    root = _package(tmp_path / "pkg", prose)
    first = _code("a", root)
    assert re.fullmatch(r"9 files sha256:[0-9a-f]{64}", first)
    b = root / "b.py"
    b.write_text(
        '"""Other words."""\n\n\ndef f():\n    """More words."""\n'
        "    from ikbench.c import helper  # another comment\n\n    return helper\n"
    )
    assert _code("a", root) == first
    b.write_text(b.read_text().replace("return helper", "return None"))
    edited = _code("a", root)
    assert edited != first
    part = root / "rendering" / "templates" / "part.html.j2"
    part.write_text("part!\n")
    assert _code("a", root) not in (first, edited)
    included = _code("a", root)
    for outside in ("d.py", "data/other.yaml", "rendering/templates/unused.html.j2"):
        with open(root / outside, "a", encoding="utf-8") as fh:
            fh.write("\nX = 1\n")
    assert _code("a", root) == included
    copy = tmp_path / "elsewhere" / "ikbench"
    shutil.copytree(root, copy)
    assert _code("a", copy) == included
    # a string that is not a docstring is code
    a, c = tmp_path / "a.py", tmp_path / "c.py"
    a.write_text('X = "one"\n')
    c.write_text('X = "two"\n')
    from ikbench.pipeline.code_fingerprints import behaviour_digest

    assert behaviour_digest(a) != behaviour_digest(c)


def test_a_jobs_code_is_the_digest_of_its_sources_and_their_behaviour():
    """job_code_files names exactly the files of job_sources (relative to the package), each
    with its behaviour digest; job_code is the SHA-256 of their sorted "name digest" lines."""
    from ikbench.pipeline import code_fingerprints as fp

    files = fp.job_code_files("montecarlo", ["PSO"])
    assert set(files) == EXPECTED[("montecarlo", ("PSO",))]
    assert files["solvers/pso.py"] == fp.behaviour_digest(PACKAGE / "solvers" / "pso.py")
    data = hashlib.sha256((PACKAGE / "data" / "paper.yaml").read_bytes()).hexdigest()
    assert fp.job_code_files("tables")["data/paper.yaml"] == data
    lines = "".join(f"{name} {files[name]}\n" for name in sorted(files))
    expected = hashlib.sha256(lines.encode()).hexdigest()
    assert fp.job_code("montecarlo", ["PSO"]) == f"{len(files)} files sha256:{expected}"
    assert fp.job_code("montecarlo", ["GA"]) != fp.job_code("montecarlo", ["PSO"])
