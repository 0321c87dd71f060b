"""Shared fixtures: the project's own config (never ../shared), validated with its defaults
filled as every entry point does, and the UR3 built from it."""

from __future__ import annotations

from pathlib import Path

import pytest

from ikbench.kinematics.pose import poses_from_config
from ikbench.kinematics.robot import DHRobot

REPO = Path(__file__).resolve().parents[1]

# The end-to-end modules (minutes each; the rest take seconds). Under pytest-xdist's --dist
# loadfile (make test) a worker takes whole files in collection order, so these start first
# instead of one of them ending the run alone. The first three are make test's three workers'
# first files, and only one of them needs the session's shared workflow run (the `shared_run`
# fixture: a worker that needs it while another builds it waits idle on its lock): the SLURM
# tests (~6 min, mostly waiting on the cluster's polling), test_workflow (its first test builds
# the shared run, -c2) and the 7-joint study (its own -c2 run, independent of it), which keep
# both cores busy. xdist hands a worker its next file once at most two tests of its current one
# are left: the SLURM worker gets the fourth file at once, the 7-joint worker the fifth when
# its study is done, and so on. So next: the minimal reruns and the recovery module, which read
# the shared run as it was after `all` (`paper_complete`, ready minutes before the whole run),
# with the refused configs (no shared run) between them; then the plugin and league modules,
# which copy the whole run.
LONG_MODULES = ("test_slurm.py", "test_workflow.py", "test_seven_joint_workflow.py",
                "test_workflow_reruns.py", "test_workflow_config.py",
                "test_workflow_recovery.py", "test_plugin_workflow.py",
                "test_league_workflow.py")  # fmt: skip


def pytest_collection_modifyitems(config, items):
    """Collect LONG_MODULES first, in that order (a stable sort: each file keeps its order)."""
    rank = {name: k for k, name in enumerate(LONG_MODULES)}
    items.sort(key=lambda item: rank.get(item.path.name, len(rank)))


def pytest_unconfigure(config):
    """End this process's Snakemake fork server (tests/snakemake_runs.py) and reap it, so that
    its runs' CPU counts in the session's."""
    import snakemake_runs

    snakemake_runs.shutdown()


@pytest.fixture(scope="session")
def repo_root() -> Path:
    return REPO


@pytest.fixture(scope="session", autouse=True)
def shared_bundles(tmp_path_factory):
    """The folder where this session's processes share the synthetic bundles
    (tests/synthetic_results.py: shared_bundle), named to them in $IKBENCH_TEST_BUNDLES: one
    build per session instead of one per xdist worker."""
    from shared_checkout import session_directory
    from synthetic_results import SHARED_BUNDLES

    folder = session_directory(tmp_path_factory) / "bundles"
    with pytest.MonkeyPatch.context() as patch:
        patch.setenv(SHARED_BUNDLES, str(folder))
        yield folder


@pytest.fixture(scope="session")
def shared_run(tmp_path_factory):
    """The end-to-end modules' one workflow run on config/test.yaml (`all`, `studies`,
    `league`), built once per session across xdist's workers: tests/shared_checkout.py. Read
    it or copy it (shared_checkout.copy_checkout); never change it."""
    from shared_checkout import shared_run as build

    return build(tmp_path_factory)


@pytest.fixture(scope="module")
def complete(shared_run, tmp_path_factory) -> Path:
    """A module's own copy of the shared run (tests/shared_checkout.py): the whole default DAG
    of config/test.yaml from scratch (-c2), then `studies`, then `league`, with its package
    snapshot in src/. Tests may write config files into it; what runs jobs copies it."""
    from shared_checkout import copy_checkout

    workdir, _ = copy_checkout(shared_run.checkout, tmp_path_factory.mktemp("complete") / "ikbench")
    return workdir


@pytest.fixture(scope="module")
def paper_complete(tmp_path_factory) -> Path:
    """A module's own copy of the shared run as it was after its `all` step
    (shared_checkout.paper_run: the paper DAG of config/test.yaml complete, no `studies` or
    `league`), ready before the whole run is: for modules that read the paper DAG alone."""
    from shared_checkout import copy_checkout, paper_run

    root = tmp_path_factory.mktemp("paper")
    workdir, _ = copy_checkout(paper_run(tmp_path_factory), root / "ikbench")
    return workdir


@pytest.fixture(scope="session")
def config() -> dict:
    """config/config.yaml validated as the workflow validates it (every solver's declared
    hyperparameters filled in: ikbench.solvers.solver_schema.validate)."""
    from ikbench.config import load_yaml
    from ikbench.solvers.solver_schema import validate

    return validate(load_yaml(REPO / "config" / "config.yaml"))


@pytest.fixture(scope="session")
def ur3(config) -> DHRobot:
    return DHRobot.from_config(config["robot"])


@pytest.fixture(scope="session")
def paper_poses(config):
    return poses_from_config(config["poses"])


def config_error(check, cfg: dict, *fragments: str) -> str:
    """The ConfigError message of ``check(cfg)``; each fragment must be in it."""
    from ikbench.config import ConfigError

    with pytest.raises(ConfigError) as info:
        check(cfg)
    message = str(info.value)
    for fragment in fragments:
        assert fragment in message, message
    return message


@pytest.fixture
def parsed_files(monkeypatch) -> list[str]:
    """The file names ``ast.parse`` is called with from now on in this test, in order."""
    import ast

    parsed: list[str] = []
    real_parse = ast.parse

    def counting_parse(source, filename="<unknown>", *args, **kwargs):
        parsed.append(Path(filename).name)
        return real_parse(source, filename, *args, **kwargs)

    monkeypatch.setattr(ast, "parse", counting_parse)
    return parsed
