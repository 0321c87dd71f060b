"""ikbench.config (the packaged schema, its defaults, validation errors naming the key),
ikbench.paper.studies (resolved studies), ikbench.paper.specs (what Snakemake records as params),
the cross checks of ikbench.pipeline.checks."""

from __future__ import annotations

import copy
from pathlib import Path

import pytest
import yaml

from conftest import config_error
from ikbench import config as ikc
from ikbench.paper import specs as ikspec
from ikbench.paper import studies as ikstudy
from ikbench.paper.pose_sets import generated_pose_names
from ikbench.pipeline.checks import check_config
from ikbench.pipeline.rule_specs import any_study, name_regex, to_json
from ikbench.solvers import metaheuristic_names
from ikbench.solvers.solver_schema import validate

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


def _validate_and_check(cfg: dict) -> None:
    """The workflow's validation (the schema with the solvers' declared sections), then the
    cross checks."""
    from ikbench.solvers.solver_schema import validate

    check_config(validate(cfg))


def _fails(cfg: dict, *fragments: str) -> str:
    return config_error(_validate_and_check, cfg, *fragments)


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
    assert cfg["lm"] == {"timing_repeats": 25}  # the LM settings' defaults: LM_HYPERPARAMETERS
    assert validate(copy.deepcopy(minimal))["lm"]["mu0"] == 1e-3  # the workflow's schema
    assert cfg["statistics"]["alpha"] == 0.05
    assert cfg["tuning"]["validation"]["count"] == 3
    assert cfg["studies"] == {}
    assert ikstudy.study_names(cfg) == ["paper"]


def test_defaults_match_snakemake_validate(raw, tmp_path):
    """ikbench.config fills the same defaults as snakemake.utils.validate (the
    Snakefile's)."""
    from snakemake.utils import validate

    from ikbench.solvers import solver_schema

    ours = ikc.validate_config(copy.deepcopy(raw))
    theirs = copy.deepcopy(raw)
    validate(theirs, str(ikc.schema_path()))
    assert ours == theirs
    # the workflow's: the packaged schema with the solvers' declared sections
    ours = solver_schema.validate(copy.deepcopy(raw))
    theirs = copy.deepcopy(raw)
    schema = tmp_path / "schema.yaml"
    schema.write_text(yaml.safe_dump(solver_schema.complete(ikc.load_schema(), raw)))
    validate(theirs, str(schema))
    assert ours == theirs
    assert ours["solvers"]["GA"]["hyperparameters"]["scheme"] == "blx"  # a declared default


def test_every_key_is_described(raw):
    """Every property of the schema, the solver sections written from the declarations
    included, has a description (directly or through its $ref)."""
    from ikbench.solvers.solver_schema import complete

    schema = complete(ikc.load_schema(), raw)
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
            if isinstance(sub, dict) and not described(sub):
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


def test_schema_solver_sections_are_the_declarations(raw):
    """The schema's solver sections are written from the solvers' declarations: exactly each
    metaheuristic's hyperparameter names, with its declared defaults, types and bounds, and
    the hybrids' polish settings; the YAML file itself names none of them."""
    from ikbench.solvers import get_solver
    from ikbench.solvers.hybrid import Hybrid
    from ikbench.solvers.solver_schema import complete

    assert ikc.load_schema()["properties"]["solvers"]["properties"] == {}
    props = complete(ikc.load_schema(), raw)["properties"]["solvers"]
    for name in metaheuristic_names():
        keys = props["properties"][name]["properties"]["hyperparameters"]["properties"]
        assert {k: v["default"] for k, v in keys.items()} == dict(get_solver(name).defaults)
    c1 = props["properties"]["PSO"]["properties"]["hyperparameters"]["properties"]["c1"]
    assert c1 == {"type": "number", "minimum": 0.0, "default": 1.8,
                  "description": "Cognitive coefficient."}  # fmt: skip
    hybrid = next(iter(props["patternProperties"].values()))
    keys = hybrid["properties"]["hyperparameters"]["properties"]
    assert set(keys) == set(get_solver("JADE+LM").defaults) - set(get_solver("JADE").defaults)
    assert set(keys) == {h.name for h in Hybrid.POLISH}
    assert keys["search_time_share"]["exclusiveMinimum"] == 0.0


def test_config_restates_no_declared_default(raw):
    """config.yaml writes no hyperparameter value (the declarations are the one source of
    the defaults); validating it as the workflow does fills every declared default in."""
    from ikbench.solvers import get_solver
    from ikbench.solvers.solver_schema import validate

    cfg = validate(copy.deepcopy(raw))

    for name, section in raw["solvers"].items():
        assert "hyperparameters" not in (section or {}), name
    for name in (*metaheuristic_names(), "JADE+LM"):
        solver = get_solver(name)
        assert solver.resolve(ikstudy.config_hyperparameters(cfg, name)) == dict(solver.defaults)
    for name in metaheuristic_names():
        assert cfg["solvers"][name]["hyperparameters"] == dict(get_solver(name).defaults)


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
    s = ikstudy.study(cfg, "paper")
    assert s.root == "results"
    assert s.poses == ("home", "industrial_painting", "near_singular")
    assert s.solvers == ("PSO", "GWO", "GA", "JADE", "ALO")
    # one job per solver: its 3 poses x 1000 runs (docs/costs.md: a job's fixed cost)
    assert s.runs == 1000 and (s.runs_per_shard, s.poses_per_shard) == (1000, 3)
    assert s.n_shards == 1 and s.shard_runs("0000") == (0, 1000)
    assert s.blocks() == {"home-near_singular": s.poses}
    cfg["protocol"].update(runs_per_shard=250, poses_per_shard=1)
    s = ikstudy.study(cfg, "paper")
    assert s.n_shards == 4 and s.shard_runs("0001") == (250, 500)
    assert list(s.blocks()) == list(s.poses)


def test_extra_studies_inherit_the_protocol(cfg):
    studies = ikstudy.studies(cfg)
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
    assert generated_pose_names({"count": 3, "prefix": "p"}) == ["p000", "p001", "p002"]
    assert generated_pose_names({"count": 1001, "prefix": "ws"})[-1] == "ws1000"


# ---------------------------------------------------------------------------- specs
def test_montecarlo_spec_depends_on_its_solver_only(cfg):
    before = to_json(
        ikspec.montecarlo_spec(cfg, any_study(cfg, "paper"), "GA", "home-near_singular", "0000")
    )
    other = copy.deepcopy(cfg)
    other["solvers"]["PSO"]["hyperparameters"]["c1"] = 1.5
    assert (
        to_json(
            ikspec.montecarlo_spec(
                other, any_study(other, "paper"), "GA", "home-near_singular", "0000"
            )
        )
        == before
    )
    changed = ikspec.montecarlo_spec(
        other, any_study(other, "paper"), "PSO", "home-near_singular", "0000"
    )
    assert to_json(changed) != to_json(
        ikspec.montecarlo_spec(cfg, any_study(cfg, "paper"), "PSO", "home-near_singular", "0000")
    )
    assert ikspec.tune_spec(other, "GA") == ikspec.tune_spec(cfg, "GA")


def test_raising_runs_keeps_existing_shards(cfg):
    spec = ikspec.montecarlo_spec(
        cfg, any_study(cfg, "paper"), "JADE", "home-near_singular", "0000"
    )
    more = copy.deepcopy(cfg)
    more["protocol"]["runs"] = 2000
    assert (
        ikspec.montecarlo_spec(more, any_study(more, "paper"), "JADE", "home-near_singular", "0000")
        == spec
    )
    assert ikstudy.study(more, "paper").n_shards == 2 * ikstudy.study(cfg, "paper").n_shards


def test_hybrid_hyperparameters(cfg):
    from ikbench.solvers.solver_schema import validate

    cfg["solvers"]["JADE+LM"] = {"hyperparameters": {"polish_tolerance": 1e-11}}
    hp = ikstudy.config_hyperparameters(validate(cfg), "JADE+LM")
    assert hp["p"] == 0.05 and hp["polish_tolerance"] == 1e-11
    assert hp["polish_max_iterations"] == 100  # the hybrid's declared default, filled in
    assert ikstudy.base_solver("JADE+LM") == "JADE" and ikstudy.base_solver("PSO") == "PSO"


def test_name_regex():
    import re

    pattern = re.compile(f"(?:{name_regex(['JADE', 'JADE+LM', 'results/x'])})")
    assert pattern.fullmatch("JADE+LM") and pattern.fullmatch("JADE")
    assert not pattern.fullmatch("JADExLM") and pattern.fullmatch("results/x")


def test_test_config_has_two_shards_per_solver_and_pose():
    cfg = ikc.load_config(TEST_CONFIG)
    paper = ikstudy.study(cfg, "paper")
    assert paper.n_shards == 2
    assert set(paper.solvers) == set(metaheuristic_names())
    assert [n for n in ikstudy.study_names(cfg) if n != "paper"] == ["tiny"]


def test_success_limits_from_the_config_else_the_schema_default(raw):
    minimal = {"robot": copy.deepcopy(raw["robot"]), "poses": copy.deepcopy(raw["poses"])}
    assert ikc.success_limits(ikc.validate_config(minimal)) == (1.0, 1.0)
    assert ikc.schema_default("statistics", "success_position_mm") == 1.0
    minimal["statistics"] = {"success_rotation_deg": 0.25}
    assert ikc.success_limits(ikc.validate_config(minimal)) == (1.0, 0.25)
    minimal["statistics"] = {"success_position_mm": 2, "success_rotation_deg": 3}
    assert ikc.success_limits(ikc.validate_config(minimal)) == (2.0, 3.0)


# ---------------------------------------------------------------------------- package data
def test_schema_is_package_data():
    """The schema ships inside the package (a non-editable install can validate); the
    workflow's conventional path links to the same file."""
    import tomllib
    from fnmatch import fnmatch
    from importlib import resources

    packaged = Path(str(resources.files("ikbench").joinpath("data/config.schema.yaml")))
    assert packaged.is_file() and not packaged.is_symlink()
    assert ikc.schema_path() == packaged
    assert ikc.load_schema() == yaml.safe_load(packaged.read_text(encoding="utf-8"))
    link = REPO / "workflow" / "schemas" / "config.schema.yaml"
    assert link.is_symlink() and link.resolve() == packaged.resolve()
    pyproject = tomllib.loads((REPO / "pyproject.toml").read_text(encoding="utf-8"))
    patterns = pyproject["tool"]["setuptools"]["package-data"]["ikbench"]
    assert any(fnmatch("data/config.schema.yaml", pattern) for pattern in patterns)


# ---------------------------------------------------------------------------- defaults
# The values the code wrote beside the schema before the schema became their only home.
FORMER_CODE_DEFAULTS = {
    "protocol": {"master_seed": 20260140, "poses": ["home", "industrial_painting", "near_singular"],
                 "solvers": ["PSO", "GWO", "GA", "JADE", "ALO"], "population": 30,
                 "max_iterations": 500, "stagnation": 300, "runs": 1000, "runs_per_shard": 250,
                 "poses_per_shard": 1, "hyperparameters": "paper", "progress_every": 50},
    "objective": {"penalty": "barrier", "eta": 1000.0, "eps": 1e-4,
                  "residual": {"kind": "matrix", "length_scale": 0.25, "form": "squared"}},
    "generate": {"ill_conditioned_fraction": 0.0, "sigma_threshold": 0.01, "sigma_floor": 0.0,
                 "prefix": "ws"},
}  # fmt: skip


def _stripped_test_config() -> dict:
    """config/test.yaml without every section and key the code used to default."""
    cfg = yaml.safe_load(TEST_CONFIG.read_text(encoding="utf-8"))
    for section in ("protocol", "objective", "lm", "tuning", "statistics", "league", "discrepancy"):
        cfg.pop(section)
    for key in ("rotation_tolerance", "runs"):
        cfg["trajectory"].pop(key)
    cfg["studies"] = {"gen": {"poses": {"generate": {"count": 2}}, "runs": 250}}
    cfg["discrepancy"] = {"hypotheses": {"wrap": {"hyperparameters": {"PSO": {"boundary": "wrap"}},
                                                  "solvers": ["PSO"]}}}  # fmt: skip
    return ikc.validate_config(cfg)


def test_every_former_code_default_is_the_schemas():
    from ikbench.discrepancy.hypotheses import heldout_spec, hypothesis_study, stage_spec
    from ikbench.league import settings as league
    from ikbench.studies.study_facts import near_singular_threshold

    cfg = _stripped_test_config()
    check_config(cfg)
    assert cfg["protocol"] == FORMER_CODE_DEFAULTS["protocol"]
    paper = ikstudy.study(cfg, "paper")
    assert paper.objective == FORMER_CODE_DEFAULTS["objective"]
    assert ikstudy.study(cfg, "gen").generate == {"count": 2, **FORMER_CODE_DEFAULTS["generate"]}
    assert ikspec.poses_spec(cfg, any_study(cfg, "paper"))["sigma_threshold"] == 0.01
    assert near_singular_threshold() == 0.01
    assert ikspec.validation_spec(cfg)["generate"] == {
        "count": 3,
        "ill_conditioned_fraction": 0.0,
        "sigma_threshold": 0.01,
        "sigma_floor": 0.0,  # the former code default of the pose generator
        "prefix": "val",
    }
    tune = ikspec.tune_spec(cfg, "PSO")
    assert (tune["particles"], tune["iterations"], tune["runs_per_pose"]) == (8, 6, 4)
    assert tune["budget"] == {"population": 30, "max_iterations": 500, "stagnation": 300}
    assert ikspec.lm_spec(cfg, any_study(cfg, "paper"))["timing_repeats"] == 25
    trajectory = ikspec.trajectory_spec(cfg, "GWO")
    assert (trajectory["rotation_tolerance"], trajectory["runs"]) == (1e-3, 20)
    assert trajectory["lm"] == {"mu0": 1e-3, "mu_decrease": 0.1, "mu_increase": 10.0,
                                "tolerance": 1e-8, "max_iterations": 100,
                                "singular_penalty": 1000.0, "singular_eps": 1e-4}  # fmt: skip
    hypothesis = hypothesis_study(cfg, "discrepancy/wrap")
    assert (hypothesis.runs, hypothesis.runs_per_shard, hypothesis.poses_per_shard) == (200, 200, 3)
    spec = heldout_spec(cfg)
    assert [spec[k] for k in ("best_of", "replicates")] == [1000, 200]
    assert spec["seed"] == cfg["protocol"]["master_seed"]
    stage = stage_spec(cfg)
    assert [stage[k] for k in ("alpha", "zero_method")] == [0.05, "wilcox"]
    cfg["league"]["solvers"] = {"PSO": None}
    shard = league.shard_spec(cfg, "UR3", "PSO", "0000")
    assert shard["queries"] == [0, 5000] and shard["random_queries"] == 10000
    assert shard["budget"]["time_limit"] == 0.005
    assert (shard["start"], shard["epsilon"]) == ("nominal", 1e-5)
    summary = league.summary_spec(cfg)
    assert summary["title"] == "IK-solver league" and summary["alpha"] == 0.05
    assert summary["robots"] == list(cfg["robots"])  # null: every registry entry at hand


def test_stats_job_takes_every_setting_from_its_spec():
    """The stats job has no defaults of its own: each value comes from the config, through
    the rule's spec (a spec without them is a KeyError naming the key)."""
    from ikbench.pipeline.rule_specs import job_spec
    from ikbench.statistics import study_tables as stats

    cfg = ikc.load_config(REPO / "config" / "config.yaml")
    assert job_spec(cfg, "stats") == {"alpha": 0.05, "zero_method": "wilcox",
                                      "success_mm": 1.0, "success_deg": 1.0}  # fmt: skip
    with pytest.raises(KeyError, match="alpha"):
        stats.run({}, {"runs": "r.parquet"}, {"parquet": ["out/a.parquet"]})


def test_merged_replaces_non_mappings_and_copies():
    base = {"a": {"b": [1, 2], "c": 1}, "d": 1}
    out = ikc.merged(base, {"a": {"b": [3]}, "d": {"e": 2}})
    assert out == {"a": {"b": [3], "c": 1}, "d": {"e": 2}}
    out["a"]["b"].append(4)
    assert base == {"a": {"b": [1, 2], "c": 1}, "d": 1}


@pytest.mark.parametrize("resource", ["data/config.schema.yaml", "data/paper.yaml",
                                      "data/tracik_published.yaml"])  # fmt: skip
def test_package_yaml_gives_what_safe_load_gives(resource):
    """The package's own YAML files parse (with libyaml where PyYAML has it) to the values
    yaml.safe_load gives, types included."""
    path = REPO / "src" / "ikbench" / resource
    expected = yaml.safe_load(path.read_text(encoding="utf-8"))
    parsed = ikc.package_yaml(resource)
    assert parsed == expected
    assert repr(parsed) == repr(expected)
