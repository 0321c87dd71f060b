"""ikbench.config: schema defaults, validation errors naming the key, resolved studies, job
specs (what Snakemake records as params) and the per-rule source inputs."""

from __future__ import annotations

import copy
import os
from pathlib import Path

import pytest
import yaml

from conftest import config_error
from ikbench import config as ikc
from ikbench import sources as iksrc

REPO = Path(__file__).resolve().parents[1]
CONFIG = REPO / "config" / "config.yaml"
TEST_CONFIG = REPO / "config" / "test.yaml"


@pytest.fixture(scope="module")
def raw() -> dict:
    with open(CONFIG, encoding="utf-8") as fh:
        return yaml.safe_load(fh)


@pytest.fixture()
def cfg(raw) -> dict:
    return ikc.validate_config(copy.deepcopy(raw))


def _fails(cfg: dict, *fragments: str) -> str:
    return config_error(ikc.validate_config, cfg, *fragments)


# ---------------------------------------------------------------------------- defaults
def test_repository_configs_are_valid():
    for path in (CONFIG, TEST_CONFIG):
        cfg = ikc.load_config(path)
        assert cfg["protocol"]["master_seed"] == 20260140


def test_defaults_fill_missing_sections(raw):
    minimal = {"robot": copy.deepcopy(raw["robot"]), "poses": copy.deepcopy(raw["poses"])}
    cfg = ikc.validate_config(minimal)
    assert cfg["protocol"]["runs"] == 1000
    assert cfg["protocol"]["population"] == 30
    assert cfg["protocol"]["max_iterations"] == 500
    assert cfg["protocol"]["stagnation"] == 300
    assert cfg["protocol"]["hyperparameters"] == "paper"
    assert cfg["objective"] == {
        "penalty": "barrier", "eta": 1000.0, "eps": 1e-4,
        "residual": {"kind": "matrix", "length_scale": 0.25, "form": "squared"},
    }  # fmt: skip
    assert cfg["lm"]["mu0"] == 1e-3 and cfg["lm"]["timing_repeats"] == 25
    assert cfg["statistics"]["alpha"] == 0.05
    assert cfg["tuning"]["validation"]["count"] == 3
    assert cfg["studies"] == {}
    assert ikc.study_names(cfg) == ["paper"]


def test_defaults_match_snakemake_validate(raw, tmp_path):
    """ikbench.config fills the same defaults as snakemake.utils.validate (the Snakefile's)."""
    from snakemake.utils import validate

    ours = ikc.validate_config(copy.deepcopy(raw))
    theirs = copy.deepcopy(raw)
    validate(theirs, str(ikc.schema_path()))
    assert ours == theirs


def test_every_key_is_described():
    """Every property of the schema has a description (directly or through its $ref)."""
    schema = ikc.load_schema()
    defs = schema["$defs"]
    missing = []

    def described(node) -> bool:
        if "description" in node:
            return True
        ref = node.get("$ref")
        return bool(ref) and described(defs[ref.rsplit("/", 1)[-1]])

    def walk(node, where):
        if not isinstance(node, dict):
            return
        for name, sub in (node.get("properties") or {}).items():
            if isinstance(sub, dict) and not described(sub) and name not in ikc.BASE_SOLVERS:
                missing.append(f"{where}.{name}")
            walk(sub, f"{where}.{name}")
        for key in ("additionalProperties", "items"):
            if isinstance(node.get(key), dict):
                walk(node[key], where)
        for sub in (node.get("patternProperties") or {}).values():
            walk(sub, where)
        for sub in node.get("oneOf", []):
            walk(sub, where)

    walk(schema, "")
    for name, sub in defs.items():
        walk(sub, f"$defs.{name}")
    assert not missing, missing


def test_schema_hyperparameters_match_the_solvers():
    """The schema lists exactly each solver's hyperparameter names (so a typo fails fast)."""
    from ikbench.solvers import get_solver

    props = ikc.load_schema()["properties"]["solvers"]
    for name in ikc.BASE_SOLVERS:
        keys = set(props["properties"][name]["properties"]["hyperparameters"]["properties"])
        assert keys == set(get_solver(name).defaults), name
    hybrid = next(iter(props["patternProperties"].values()))
    keys = set(hybrid["properties"]["hyperparameters"]["properties"])
    assert keys == set(get_solver("JADE+LM").defaults) - set(get_solver("JADE").defaults)


def test_config_hyperparameters_are_the_solver_defaults(cfg):
    """config.yaml states every paper value; they equal the solvers' built-in defaults."""
    from ikbench.solvers import get_solver

    for name in (*ikc.BASE_SOLVERS, "JADE+LM"):
        solver = get_solver(name)
        assert solver.resolve(ikc.config_hyperparameters(cfg, name)) == dict(solver.defaults)


# ---------------------------------------------------------------------------- errors
def test_unknown_top_level_key(cfg):
    cfg["protokol"] = {}
    _fails(cfg, "protokol")


def test_unknown_nested_key_names_its_path(cfg):
    cfg["protocol"]["runz"] = 10
    _fails(cfg, "config key protocol", "runz")


def test_unknown_hyperparameter(cfg):
    cfg["solvers"]["GA"]["hyperparameters"]["p_c"] = 0.9
    _fails(cfg, "solvers.GA.hyperparameters", "p_c")


def test_wrong_type_and_value(cfg):
    bad = copy.deepcopy(cfg)
    bad["protocol"]["runs"] = "many"
    _fails(bad, "protocol.runs")
    bad = copy.deepcopy(cfg)
    bad["objective"]["penalty"] = "huge"
    _fails(bad, "objective.penalty", "huge")


def test_runs_must_be_whole_shards(cfg):
    cfg["protocol"]["runs"] = 1010
    _fails(cfg, "protocol.runs", "multiple of runs_per_shard")


def test_study_errors(cfg):
    bad = copy.deepcopy(cfg)
    bad["studies"]["penalty_none"]["poses"] = ["home", "nowhere"]
    _fails(bad, "studies.penalty_none.poses", "nowhere")
    bad = copy.deepcopy(cfg)
    bad["studies"]["penalty_none"]["solvers"] = ["PSO", "XYZ+LM"]
    _fails(bad, "studies.penalty_none.solvers", "XYZ+LM")
    bad = copy.deepcopy(cfg)
    bad["studies"]["shards"] = {"runs": 10, "runs_per_shard": 10}
    _fails(bad, "studies.shards", "reserved")
    bad = copy.deepcopy(cfg)
    bad["studies"]["penalty_none"]["objective"]["penalty"] = "none"
    bad["studies"]["penalty_none"]["objective"]["weight"] = 2
    _fails(bad, "studies.penalty_none.objective", "weight")
    bad = copy.deepcopy(cfg)
    bad["studies"]["other"] = copy.deepcopy(bad["studies"]["workspace"])
    _fails(bad, "studies.other.poses.generate.prefix", "workspace")


def test_tuned_needs_tuning(cfg):
    cfg["protocol"]["hyperparameters"] = "tuned"
    cfg["tuning"]["solvers"] = ["PSO"]
    _fails(cfg, "protocol.hyperparameters", "GWO")


def test_tuning_box_order(cfg):
    cfg["solvers"]["GA"]["tuning"]["pc"] = [0.9, 0.5]
    _fails(cfg, "solvers.GA.tuning.pc")


# ---------------------------------------------------------------------------- studies
def test_paper_study(cfg):
    s = ikc.study(cfg, "paper")
    assert s.root == "results"
    assert s.poses == ("home", "industrial_painting", "near_singular")
    assert s.solvers == ("PSO", "GWO", "GA", "JADE", "ALO")
    assert s.runs == 1000 and s.n_shards == 1000 // s.runs_per_shard
    assert s.shard_runs("0001") == (s.runs_per_shard, 2 * s.runs_per_shard)
    assert list(s.blocks()) == list(s.poses)


def test_extra_studies_inherit_the_protocol(cfg):
    studies = ikc.studies(cfg)
    assert list(studies) == [
        "paper", "penalty_none", "penalty_barrier", "penalty_smooth", "residual_physical",
        "workspace",
    ]  # fmt: skip
    for name in ("penalty_none", "penalty_barrier", "penalty_smooth", "residual_physical"):
        s = studies[name]
        assert s.root == f"results/{name}" and s.group == "penalty_ablation"
        assert s.poses == studies["paper"].poses and s.runs == 100
        assert s.solvers[-1] == "JADE+LM" and s.budget() == studies["paper"].budget()
    assert studies["penalty_smooth"].objective["penalty"] == "smooth"
    physical = studies["residual_physical"].objective
    assert physical["residual"] == {"kind": "physical", "length_scale": 0.25, "form": "squared"}
    assert physical["penalty"] == "barrier"
    ws = studies["workspace"]
    assert ws.poses[0] == "ws000" and ws.poses[-1] == "ws099" and len(ws.poses) == 100
    assert ws.runs == 20 and ws.n_shards == 1
    blocks = ws.blocks()
    assert len(blocks) == 10 and blocks["ws010-ws019"] == tuple(f"ws0{i}" for i in range(10, 20))


def test_generated_names():
    assert ikc.generated_pose_names({"count": 3, "prefix": "p"}) == ["p000", "p001", "p002"]
    assert ikc.generated_pose_names({"count": 1001})[-1] == "ws1000"


# ---------------------------------------------------------------------------- specs
def test_montecarlo_spec_depends_on_its_solver_only(cfg):
    before = ikc.to_json(ikc.montecarlo_spec(cfg, "paper", "GA", "home", "0000"))
    other = copy.deepcopy(cfg)
    other["solvers"]["PSO"]["hyperparameters"]["c1"] = 1.5
    assert ikc.to_json(ikc.montecarlo_spec(other, "paper", "GA", "home", "0000")) == before
    assert ikc.to_json(ikc.montecarlo_spec(other, "paper", "PSO", "home", "0000")) != ikc.to_json(
        ikc.montecarlo_spec(cfg, "paper", "PSO", "home", "0000")
    )
    assert ikc.tune_spec(other, "GA") == ikc.tune_spec(cfg, "GA")


def test_raising_runs_keeps_existing_shards(cfg):
    spec = ikc.montecarlo_spec(cfg, "paper", "JADE", "near_singular", "0002")
    more = copy.deepcopy(cfg)
    more["protocol"]["runs"] = 2000
    assert ikc.montecarlo_spec(more, "paper", "JADE", "near_singular", "0002") == spec
    assert ikc.study(more, "paper").n_shards == 2 * ikc.study(cfg, "paper").n_shards


def test_hybrid_hyperparameters(cfg):
    hp = ikc.config_hyperparameters(cfg, "JADE+LM")
    assert hp["p"] == 0.05 and hp["polish_tolerance"] == 1e-12
    assert ikc.base_solver("JADE+LM") == "JADE" and ikc.base_solver("PSO") == "PSO"


def test_name_regex():
    import re

    pattern = re.compile(f"(?:{ikc.name_regex(['JADE', 'JADE+LM', 'results/x'])})")
    assert pattern.fullmatch("JADE+LM") and pattern.fullmatch("JADE")
    assert not pattern.fullmatch("JADExLM") and pattern.fullmatch("results/x")


# ---------------------------------------------------------------------------- sources
def _rel(paths):
    return {os.path.relpath(p, iksrc.package_dir()) for p in paths}


def test_montecarlo_sources_are_per_solver():
    pso = _rel(iksrc.rule_sources("montecarlo", "PSO"))
    assert {"solvers/pso.py", "solvers/base.py", "objective.py", "kernels.py", "runner.py",
            "seeding.py", "records.py", "analytic.py"} <= pso  # fmt: skip
    assert not {"solvers/alo.py", "solvers/ga.py", "solvers/hybrid.py", "solvers/lm.py", "lm.py",
                "tuning.py"} & pso  # fmt: skip
    hybrid = _rel(iksrc.rule_sources("montecarlo", "JADE+LM"))
    assert {"solvers/jade.py", "solvers/hybrid.py", "solvers/lm.py", "lm.py"} <= hybrid
    assert {"solvers/lm.py", "lm.py"} <= _rel(iksrc.rule_sources("montecarlo", "LM"))
    assert "solvers/pso.py" not in hybrid
    alo = _rel(iksrc.rule_sources("montecarlo", "ALO"))
    assert {"solvers/alo.py", "solvers/_walks.py"} <= alo


def test_sources_exist():
    cases = [("compile", None), ("poses", None), ("gather", None), ("lm", None),
             ("trajectory_gather", None), ("tune", "GWO"), ("trajectory", "LM")]  # fmt: skip
    for rule, solver in cases:
        files = iksrc.rule_sources(rule, solver)
        assert files and all(Path(f).is_file() for f in files)
    assert "tuning.py" in _rel(iksrc.rule_sources("tune", "GWO"))
    assert "solvers/pso.py" in _rel(iksrc.rule_sources("tune", "GWO"))  # the wrapper
    assert "study_poses.py" in _rel(iksrc.rule_sources("poses"))


def test_report_sources_hold_every_template_the_report_renders():
    """Editing a template the report renders reruns the report: each is a code input."""
    names = {Path(f).name for f in iksrc.report_job_sources("ikbench.report.render")}
    assert {"report.html.j2", "report.tex.j2", "discrepancy_link.html.j2",
            "discrepancy_link.tex.j2", "methods.txt.j2", "findings.txt.j2"} <= names  # fmt: skip


def test_test_config_has_two_shards_per_solver_and_pose():
    cfg = ikc.load_config(TEST_CONFIG)
    paper = ikc.study(cfg, "paper")
    assert paper.n_shards == 2
    assert set(paper.solvers) == set(ikc.BASE_SOLVERS)
    assert [n for n in ikc.study_names(cfg) if n != "paper"] == ["tiny"]


def test_success_limits_from_the_config_else_the_schema_default():
    schema = ikc.load_schema()["properties"]["statistics"]["properties"]
    defaults = (schema["success_position_mm"]["default"], schema["success_rotation_deg"]["default"])
    assert ikc.success_limits({}) == defaults == (1.0, 1.0)
    assert ikc.success_limits({"statistics": {"success_rotation_deg": 0.25}}) == (1.0, 0.25)
    section = {"success_position_mm": 2, "success_rotation_deg": 3}
    assert ikc.success_limits({"statistics": section}) == (2.0, 3.0)
