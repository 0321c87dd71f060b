"""``ikbench solve`` given careless or hostile input (issue 33): every case ends in one line
naming the file, key or element and the problem, exit status 2, nothing written; prismatic
joints are printed in millimetres with the unit in the key; --targets takes a URDF robot."""

from __future__ import annotations

import json

import numpy as np
import pyarrow.parquet as pq
import pytest
import yaml
from scipy.spatial.transform import Rotation

from hostile import SECRET, run_limited
from ikbench.cli.dispatch import main
from ikbench.kinematics.urdf_load import load_urdf_chain

SLIDE = """<robot name="slide">
<link name="base"/><link name="a"/><link name="b"/><link name="tip"/>
<joint name="turn" type="revolute"><parent link="base"/><child link="a"/><axis xyz="0 0 1"/>
  <limit lower="-3" upper="3"/></joint>
<joint name="slide" type="prismatic"><parent link="a"/><child link="b"/>
  <origin xyz="0 0 0.1"/><axis xyz="1 0 0"/><limit lower="0" upper="0.5"/></joint>
<joint name="tilt" type="revolute"><parent link="b"/><child link="tip"/>
  <origin xyz="0 0 0.1"/><axis xyz="0 1 0"/><limit lower="-3" upper="3"/></joint>
</robot>
"""


SOLVE_PSO = ["--pose", "home", "--solver", "PSO"]
TARGETS = ["--targets", "t.npy", "--out", "a.parquet"]


@pytest.fixture
def folder(tmp_path, repo_root, monkeypatch):
    """A working folder with the test config, the slide robot and its config."""
    monkeypatch.chdir(tmp_path)
    base = yaml.safe_load((repo_root / "config" / "test.yaml").read_text())
    (tmp_path / "test.yaml").write_text(yaml.safe_dump(base))
    (tmp_path / "slide.urdf").write_text(SLIDE)
    slide = {**base, "robot": {"name": "slide", "urdf": str(tmp_path / "slide.urdf"),
                               "base_link": "base", "tip_link": "tip"}}  # fmt: skip
    (tmp_path / "slide.yaml").write_text(yaml.safe_dump(slide))
    return tmp_path


def _fails(capsys, folder, *argv, fragments=()) -> str:
    """The one error line of a command that must exit 2 and write nothing."""
    before = sorted(p.name for p in folder.iterdir())
    with pytest.raises(SystemExit) as stop:
        main(["solve", *argv])
    err = capsys.readouterr().err
    assert stop.value.code == 2
    assert "Traceback" not in err and SECRET not in err
    lines = err.strip().splitlines()
    assert lines[0].startswith("usage:") and lines[-1].startswith("ikbench solve: error: ")
    assert all(line.startswith(" ") or line.startswith("[") for line in lines[1:-1]), err
    for fragment in fragments:
        assert fragment in lines[-1], (fragment, lines[-1])
    assert sorted(p.name for p in folder.iterdir()) == before, "something was written"
    return lines[-1]


def _slide_target(q):
    chain = load_urdf_chain("slide.urdf", "base", "tip")
    T = chain.fk(q)
    return T, [*T[:3, 3], *Rotation.from_matrix(T[:3, :3]).as_rotvec()]


def test_a_prismatic_joint_is_printed_in_mm_with_the_unit_in_the_key(folder, capsys):
    """The solve of FK(q*) with the slide at 0.1 m: JSON q_mm 100 (null in q_deg), the
    revolute joints in degrees (null in q_mm); text: 100.0000 mm, not 5.7296."""
    q_star = [0.3, 0.1, -0.2]
    _, vector = _slide_target(q_star)
    args = ["--pose-vector", *(str(float(v)) for v in vector), "--solver", "LM", "--config",
            "slide.yaml"]  # fmt: skip
    assert main(["solve", *args, "--json"]) == 0
    record = json.loads(capsys.readouterr().out.splitlines()[0])
    assert record["converged"]
    assert record["q_deg"][1] is None and record["q_mm"][0] is None and record["q_mm"][2] is None
    np.testing.assert_allclose(record["q_mm"][1], 100.0, atol=1e-4)
    np.testing.assert_allclose([record["q_deg"][0], record["q_deg"][2]],
                               np.degrees([0.3, -0.2]), atol=1e-4)  # fmt: skip
    assert main(["solve", *args]) == 0
    text = capsys.readouterr().out
    line = next(x for x in text.splitlines() if x.strip().startswith("q "))
    assert "100.0000 mm" in line and "17.1887 deg" in line and "-11.4592 deg" in line
    assert "5.7296" not in text


def test_a_revolute_robot_keeps_q_deg_alone(folder, capsys):
    assert main(["solve", "--pose", "home", "--solver", "LM", "--json", "--config",
                 "test.yaml"]) == 0  # fmt: skip
    record = json.loads(capsys.readouterr().out.splitlines()[0])
    assert len(record["q_deg"]) == 6 and "q_mm" not in record


def test_targets_take_a_urdf_robot(folder, capsys):
    """--targets used to ask for robot.dh: the slide robot's FK targets are solved to FK."""
    qs = np.random.default_rng(33).uniform([-2.5, 0.05, -2.5], [2.5, 0.45, 2.5], (4, 3))
    np.save("slide.npy", np.stack([_slide_target(q)[0] for q in qs]))
    assert main(["solve", "--targets", "slide.npy", "--out", "a.parquet", "--config",
                 "slide.yaml"]) == 0  # fmt: skip
    assert "4 targets: 4 solved" in capsys.readouterr().out
    answers = pq.read_table("a.parquet").to_pandas()
    chain = load_urdf_chain("slide.urdf", "base", "tip")
    for q, target in zip(answers["q"], np.load("slide.npy"), strict=True):
        np.testing.assert_allclose(chain.fk(np.asarray(q))[:3, 3], target[:3, 3], atol=1e-5)


def _targets(folder, dtype=np.float64):
    T = np.tile(np.eye(4), (3, 1, 1))
    T[:, :3, 3] = [0.2, -0.1, 0.3]
    np.save(folder / "t.npy", T.astype(dtype))
    return folder / "t.npy"


@pytest.mark.parametrize(
    "edit, fragment",
    [
        ((b"(3, 4, 4)", b"(99999999999, 4, 4)"), "99,999,999,999 targets, more than the limit"),
        ((b"(3, 4, 4)", b"(3, 4, 9)"), "targets must have shape (M, 4, 4)"),
        ((b"(3, 4, 4)", b"(9, 4, 4)"), "the .npy header announces 1,152 bytes of data, the "
                                       "file holds 384"),
        ((b"'<f8'", b"'|O8'"), "values of type object"),
        ((b"'<f8'", b"'<f8!"), "not a .npy array (Cannot parse header)"),
    ],
)  # fmt: skip
def test_a_forged_npy_header_is_refused_before_any_allocation(folder, capsys, edit, fragment):
    path = _targets(folder)
    path.write_bytes(path.read_bytes().replace(*edit))
    _fails(capsys, folder, *TARGETS, "--config", "test.yaml", fragments=("t.npy: ", fragment))


def test_complex_targets_are_refused_not_cast(folder, capsys):
    _targets(folder, np.complex128)
    fragment = "t.npy: complex values (complex128); targets must be real numbers"
    _fails(capsys, folder, *TARGETS, "--config", "test.yaml", fragments=(fragment,))


@pytest.mark.parametrize(
    "out, fragment",
    [("d.parquet", "--out d.parquet: d.parquet is a directory, not a file"),
     ("nowhere/a.parquet", "--out nowhere/a.parquet: the folder nowhere does not exist"),
     ("e.parquet", "--out e.parquet: e.parquet.sha256 is a directory, not a file")],
)  # fmt: skip
def test_out_naming_a_directory_writes_nothing_not_even_a_digest(folder, capsys, out, fragment):
    """Refused before the solve; the digest beside the file used to be left behind."""
    _targets(folder)
    (folder / "d.parquet").mkdir()
    (folder / "e.parquet.sha256").mkdir()
    argv = ["--targets", "t.npy", "--out", out, "--config", "test.yaml"]
    _fails(capsys, folder, *argv, fragments=(fragment,))
    assert not (folder / "d.parquet.sha256").exists()


@pytest.mark.parametrize(
    "argv, fragment",
    [
        (["--population", "1000000000"],
         "argument --population: must be from 1 to 100,000 (ikbench.cli.bounds.MAX_POPULATION"),
        (["--seed", str(2**64)],
         "argument --seed: must be a whole number from 0 to 2**64 - 1 (18446744073709551615), "
         "got 18446744073709551616"),
        (["--seed", "2**64"], "argument --seed: not a whole number: '2**64'"),
    ],
)  # fmt: skip
def test_absurd_numbers_on_the_command_line_are_refused(folder, capsys, argv, fragment):
    _fails(
        capsys,
        folder,
        "--pose",
        "home",
        "--solver",
        "PSO",
        *argv,
        "--config",
        "test.yaml",
        fragments=(fragment,),
    )


def _huge_limits(cfg):
    cfg["robot"]["joint_limits"] = {"lower": [-1e308] * 6, "upper": [1e308] * 6}


@pytest.mark.parametrize(
    "edit, argv, fragment",
    [
        (_huge_limits, SOLVE_PSO, "robot.joint_limits.lower[0]: -1e+308 is beyond +-10000 (rad"),
        (lambda cfg: cfg["protocol"].update(master_seed=2**64), TARGETS,
         "config key protocol.master_seed: must be a whole number from 0"),
        (lambda cfg: cfg["protocol"].update(population=10**9), SOLVE_PSO,
         "config key protocol.population: must be from 1 to 100,000"),
    ],
)  # fmt: skip
def test_absurd_numbers_in_the_config_name_the_key(folder, capsys, edit, argv, fragment):
    cfg = yaml.safe_load((folder / "test.yaml").read_text())
    edit(cfg)
    (folder / "edited.yaml").write_text(yaml.safe_dump(cfg))
    _fails(capsys, folder, *argv, "--config", "edited.yaml", fragments=(fragment,))


def test_a_config_that_is_not_utf8_or_not_a_file_is_named(folder, capsys):
    (folder / "latin.yaml").write_bytes(b"robot:\n  name: caf\xe9\n")
    (folder / "configs").mkdir()
    for name, fragment in (("latin.yaml", "latin.yaml: not UTF-8 text (byte 0xe9 at offset 18)"),
                           ("configs", "configs: a directory, not a config file")):  # fmt: skip
        _fails(capsys, folder, *SOLVE_PSO, "--config", name, fragments=(fragment,))


def test_a_robot_file_with_a_repeated_joint_name_stops_the_cli(folder, capsys):
    (folder / "slide.urdf").write_text(SLIDE.replace('name="tilt"', 'name="turn"'))
    _fails(capsys, folder, "--pose-vector", "0.1", "0", "0.2", "0", "0", "0", "--solver", "LM",
           "--config", "slide.yaml",
           fragments=("slide.urdf: <joint name='turn'> (line 7) repeats the name of the <joint> "
                      "on line 3",))  # fmt: skip


def test_an_alias_bomb_config_stops_the_cli_in_one_line(folder):
    """The command line in a child process with a 1.5 GiB address space (numba needs ~1
    GiB)."""
    from test_hostile_config import BOMB

    (folder / "bomb.yaml").write_text(BOMB)
    done = run_limited(f"""
        import sys
        sys.argv = ["ikbench", "solve", "--pose", "home", "--solver", "LM", "--config",
                    {str(folder / "bomb.yaml")!r}]
        from ikbench.cli.dispatch import main
        sys.exit(main())
    """, memory_mb=1536, timeout=120)  # fmt: skip
    assert done.returncode == 2, done.stderr[-2000:]
    last = done.stderr.strip().splitlines()[-1]
    assert last.startswith("ikbench solve: error: ") and "config key l6: expands to more" in last
    assert "Traceback" not in done.stderr
