"""Fuzzing the readers of files from strangers (issue 33): URDF, xacro, YAML configs and
targets files, each a valid file mutated at random (seeded: the same cases every run; a few
hundred in all, each under a deadline). Every case must end in one of two ways:

- refused: the reader's own error (ChainError, ConfigError, ValueError) in one line, never
  another exception (a traceback for the user), never a hang past the deadline;
- answered: and then the answer is the file's, by an independent reading of it (the URDF's
  FK from scratch with xml.etree and scipy.spatial.transform; the DH robot's FK as the product
  of its A_i; the targets as numpy or pyarrow read them).

A case that ends otherwise fails the test, with its input kept under the test's tmp_path.
Each fuzz also asserts that both ends occur, so that it cannot pass by refusing everything.
"""

from __future__ import annotations

import copy
import re
import traceback

import numpy as np
import pytest

from hostile import deadline, reference_fk
from ikbench.kinematics import xacro_expand
from ikbench.kinematics.chain import ChainError
from ikbench.kinematics.urdf_load import load_urdf_chain
from test_urdf_chain import SYNTHETIC

TOKENS = [
    "nan", "inf", "-inf", "1e308", "-1e308", "1e-320", "-0", "9" * 30, "", " ", "<", ">", "/>",
    '"', "'", "&", "&x;", "<!ENTITY x 'y'>", "]]>", "${", "}", "$(", ")", "*a", "&a ", "<<: ",
    "- ", ": ", "\n", "\t", "[", "]", "{", ",", "#", "!!python/object/apply:os.system", "\x00",
    "\ufffd", "\u00e9", "joint", "link", "revolute", "prismatic", "fixed", "continuous",
    "floating", "1", "0.5", "-2",
]  # fmt: skip
NUMBER = re.compile(r"-?\d+(?:\.\d+)?(?:e-?\d+)?")
NUMBERS = ["nan", "inf", "-1e308", "1e308", "1e5", "-7.5", "0", "1e-320", "3", "0.25", "2e4"]


def mutate(text: str, rng: np.random.Generator, rounds: int = 2) -> str:
    """``text`` after ``rounds`` random edits: delete, insert a token, duplicate or move a
    span, replace a number, truncate."""
    for _ in range(rounds):
        op = int(rng.integers(6))
        i = int(rng.integers(len(text) + 1))
        j = min(len(text), i + int(rng.integers(1, 60)))
        if op == 0:
            text = text[:i] + text[j:]
        elif op == 1:
            text = text[:i] + TOKENS[int(rng.integers(len(TOKENS)))] + text[i:]
        elif op == 2:
            text = text[:j] + text[i:j] + text[j:]
        elif op == 3:
            k = int(rng.integers(len(text) + 1))
            span, rest = text[i:j], text[:i] + text[j:]
            k = min(k, len(rest))
            text = rest[:k] + span + rest[k:]
        elif op == 4:
            found = list(NUMBER.finditer(text))
            if found:
                m = found[int(rng.integers(len(found)))]
                new = NUMBERS[int(rng.integers(len(NUMBERS)))]
                text = text[: m.start()] + new + text[m.end() :]
        elif rng.random() < 0.3:
            text = text[:i]
    return text


class Outcomes:
    """Counts of refusals and answers, and the cases that ended otherwise."""

    def __init__(self, folder):
        self.folder, self.refused, self.answered, self.bad = folder, 0, 0, []

    def refusal(self, exc: Exception) -> None:
        assert "\n" not in str(exc).strip(), str(exc)
        self.refused += 1

    def failure(self, case: int, text, problem: str) -> None:
        kept = self.folder / f"case{case:04d}.input"
        kept.write_bytes(text if isinstance(text, bytes) else text.encode("utf-8", "replace"))
        self.bad.append(f"case {case} ({kept}): {problem}")

    def check(self, least: int) -> None:
        assert not self.bad, "\n".join(self.bad[:5])
        assert self.refused >= least and self.answered >= least, (self.refused, self.answered)


def _run(outcomes, case, text, refused_types, answer, seconds=20.0):
    """One case: ``answer()`` returns a problem (str) or None; a refused_types exception is a
    refusal; anything else or a hang is a failure."""
    try:
        with deadline(seconds):
            problem = answer()
    except refused_types as exc:
        try:
            outcomes.refusal(exc)
        except AssertionError as multi:
            outcomes.failure(case, text, f"message of more than one line: {multi}")
        return
    except Exception as exc:  # the point: no other exception may escape a reader
        summary = traceback.format_exception_only(type(exc), exc)[-1].strip()
        outcomes.failure(case, text, f"{summary[:300]}")
        return
    if problem:
        outcomes.failure(case, text, problem)
    else:
        outcomes.answered += 1


# ---------------------------------------------------------------------------- URDF
URDF = SYNTHETIC  # every joint kind, fixed joints before, between and after, a side branch


def _urdf_answer(path, text, rng):
    def answer():
        chain = load_urdf_chain(str(path), "world", "tool", continuous_range=(-3.0, 3.0))
        for q in rng.uniform(chain.lower, chain.upper, (3, chain.n_joints)):
            T, ref = chain.fk(q), reference_fk(text, "world", "tool", q)
            scale = 1.0 + float(np.max(np.abs(ref[:3, 3])))
            if not np.allclose(T, ref, rtol=0, atol=1e-9 * scale):
                return f"FK {T.tolist()} differs from the file's {ref.tolist()} at q {q.tolist()}"
        return None

    return answer


def test_fuzzed_urdf_is_refused_in_one_line_or_read_right(tmp_path):
    rng = np.random.default_rng(3301)
    outcomes = Outcomes(tmp_path)
    for case in range(250):
        text = mutate(URDF, rng, rounds=int(rng.integers(1, 4)))
        path = tmp_path / f"r{case}.urdf"
        path.write_text(text, encoding="utf-8", errors="surrogatepass")
        _run(outcomes, case, text, ChainError, _urdf_answer(path, text, rng))
    outcomes.check(least=25)


XACRO = """<robot xmlns:xacro="http://www.ros.org/wiki/xacro" name="fuzz">
  <xacro:property name="props" value="${load_yaml('props.yaml')}"/>
  <xacro:property name="h" value="0.2"/>
  <xacro:include filename="links.xacro"/>
  <xacro:macro name="rev" params="n parent child z:=0.1 axis:='0 0 1'">
    <joint name="${n}" type="revolute"><parent link="${parent}"/><child link="${child}"/>
      <origin xyz="0 0 ${z}" rpy="0 ${pi/2} 0"/><axis xyz="${axis}"/>
      <limit lower="${-props['q']}" upper="${props['q']}" effort="1" velocity="1"/></joint>
  </xacro:macro>
  <xacro:rev n="j1" parent="base" child="a" z="${h}"/>
  <xacro:rev n="j2" parent="a" child="b" z="${2*h}" axis="0 1 0"/>
  <joint name="tool_fixed" type="fixed"><parent link="b"/><child link="tool"/>
    <origin xyz="0.05 0 0" rpy="0.1 0.2 0.3"/></joint>
</robot>
"""
LINKS = """<robot xmlns:xacro="http://www.ros.org/wiki/xacro">
  <link name="base"/><link name="a"/><link name="b"/><link name="tool"/>
</robot>
"""


def test_fuzzed_xacro_is_refused_in_one_line_or_read_right(tmp_path, monkeypatch):
    """The xacro's expansion (our child's answer, the document the chain records) read from
    scratch gives the chain's FK."""
    monkeypatch.setattr(xacro_expand, "XACRO_TIME_S", 5.0)
    monkeypatch.setattr(xacro_expand, "XACRO_MEMORY_BYTES", 512 * 2**20)
    package = tmp_path / "pkg"
    package.mkdir()
    (package / "package.xml").write_text("<package/>")
    (package / "links.xacro").write_text(LINKS)
    (package / "props.yaml").write_text("name: fuzz\nq: 1.5\n")
    rng = np.random.default_rng(3302)
    outcomes = Outcomes(tmp_path)
    for case in range(40):
        text = mutate(XACRO, rng, rounds=1)
        path = package / f"r{case}.urdf.xacro"
        path.write_text(text, encoding="utf-8", errors="surrogatepass")

        def answer(path=path):
            chain = load_urdf_chain(str(path), "base", "tool")
            q = rng.uniform(chain.lower, chain.upper)
            ref = reference_fk(chain.urdf_text, "base", "tool", q)
            if not np.allclose(chain.fk(q), ref, rtol=0, atol=1e-9):
                return f"FK differs from the expanded document's at q {q.tolist()}"
            return None

        _run(outcomes, case, text, ChainError, answer, seconds=30.0)
    outcomes.check(least=5)


# ---------------------------------------------------------------------------- YAML
def _dh_fk(section, q) -> np.ndarray:
    """The flange pose of a DH table: the product of A_i = Rz(q) Tz(d) Tx(a) Rx(alpha),
    written out here (independent of ikbench.kinematics)."""
    T = np.eye(4)
    for a, alpha, d, qi in zip(section["a"], section["alpha"], section["d"], q, strict=True):
        ct, st, ca, sa = np.cos(qi), np.sin(qi), np.cos(alpha), np.sin(alpha)
        T = T @ np.array([[ct, -st * ca, st * sa, a * ct], [st, ct * ca, -ct * sa, a * st],
                          [0, sa, ca, d], [0, 0, 0, 1]])  # fmt: skip
    return T


def test_fuzzed_configs_are_refused_in_one_line_or_read_right(tmp_path, repo_root):
    from ikbench.config import ConfigError, load_config
    from ikbench.kinematics.robots import load_robot
    from ikbench.pipeline.checks import check_workflow_config

    base = (repo_root / "config" / "test.yaml").read_text()
    robot_end = base.index("\n# Table 4")  # two thirds of the edits fall in the robot section
    rng = np.random.default_rng(3303)
    outcomes = Outcomes(tmp_path)
    for case in range(150):
        if rng.random() < 2 / 3:
            text = mutate(base[:robot_end], rng, int(rng.integers(1, 3))) + base[robot_end:]
        else:
            text = mutate(base, rng, int(rng.integers(1, 3)))
        path = tmp_path / f"c{case}.yaml"
        path.write_text(text, encoding="utf-8", errors="surrogatepass")

        def answer(path=path):
            cfg = load_config(path)
            check_workflow_config(copy.deepcopy(cfg))
            robot = load_robot(cfg["robot"])
            for q in rng.uniform(robot.lower, robot.upper, (3, robot.n_joints)):
                if not np.allclose(robot.fk(q), _dh_fk(cfg["robot"]["dh"], q), atol=1e-12):
                    return f"FK differs from the DH table's at q {q.tolist()}"
            return None

        _run(outcomes, case, text, (ConfigError, ChainError), answer)
    outcomes.check(least=15)


# ---------------------------------------------------------------------------- targets
def _targets_answer(path, kind):
    from ikbench.cli.targets_file import read_targets

    def answer():
        ours = read_targets(path)
        if kind == "npy":
            plain = np.load(path, allow_pickle=False)
            if np.iscomplexobj(plain) or plain.dtype.kind not in "fiu":
                return f"answered for a {plain.dtype} array"
            plain = plain.astype(np.float64)
        else:
            import pyarrow.parquet as pq

            table = pq.read_table(path)
            plain = np.column_stack([table.column(c).to_numpy() for c in "x y z rx ry rz".split()])
        if plain.ndim == 3:
            same = np.array_equal(ours, plain, equal_nan=True)
        else:
            same = np.array_equal(ours[:, :3, 3], plain[:, :3], equal_nan=True)
        return None if same else "the targets differ from the file's numbers"

    return answer


def test_fuzzed_targets_files_are_refused_in_one_line_or_read_right(tmp_path):
    """Byte edits of a .npy file (its header text included: shape, dtype) and of a Parquet
    file; an answer must be the numbers numpy or pyarrow read from the same file."""
    import io

    import pyarrow as pa
    import pyarrow.parquet as pq

    rng = np.random.default_rng(3304)
    transforms = np.tile(np.eye(4), (5, 1, 1))
    transforms[:, :3, 3] = rng.uniform(-0.3, 0.3, (5, 3))
    buffer = io.BytesIO()
    np.save(buffer, transforms)
    npy = buffer.getvalue()
    rows = rng.uniform(-0.5, 0.5, (5, 6))
    buffer = io.BytesIO()
    pq.write_table(pa.table({c: rows[:, k] for k, c in enumerate("x y z rx ry rz".split())}),
                   buffer)  # fmt: skip
    parquet = buffer.getvalue()
    header_edits = [(b"(5, 4, 4)", b"(99999999999, 4, 4)"), (b"(5, 4, 4)", b"(5, 6)"),
                    (b"(5, 4, 4)", b"(4, 4, 4)"), (b"'<f8'", b"'<c16'"), (b"'<f8'", b"'|O'"),
                    (b"'<f8'", b"'<i4'"), (b"'<f8'", b"'<U2'"), (b"False", b"True"),
                    (b"'<f8'", b"[('a', '<f8')]")]  # fmt: skip
    outcomes = Outcomes(tmp_path)
    for case in range(160):
        kind = "npy" if case % 4 else "parquet"
        data = bytearray(npy if kind == "npy" else parquet)
        if kind == "npy" and rng.random() < 0.5:
            old, new = header_edits[int(rng.integers(len(header_edits)))]
            data = bytearray(bytes(data).replace(old, new, 1))
        for _ in range(int(rng.integers(0, 3))):
            at = int(rng.integers(len(data)))
            data[at] = int(rng.integers(256))
        if rng.random() < 0.2:
            data = data[: int(rng.integers(len(data)))]
        path = tmp_path / f"t{case}.{kind}"
        path.write_bytes(bytes(data))
        _run(outcomes, case, bytes(data), ValueError, _targets_answer(path, kind))
    outcomes.check(least=10)


@pytest.mark.parametrize("seed", [0])
def test_mutation_is_seeded(seed):
    """The same seed gives the same cases (a failing case can be replayed)."""
    first = mutate(URDF, np.random.default_rng(seed), 3)
    assert first == mutate(URDF, np.random.default_rng(seed), 3) and first != URDF
