"""Robot files from strangers (issue 33): duplicate names, non-finite and absurd numbers,
entities, size bounds, a 100,000-link file, package resources, and xacro under its time and
memory limits with its file accesses confined to the robot's package folder. Every refusal is
one line naming the file and the element or limit, and never quotes a planted secret."""

from __future__ import annotations

import os

import numpy as np
import pytest

from hostile import SECRET, deadline, fifo, one_line, reference_fk
from ikbench.kinematics import urdf_xml, xacro_expand
from ikbench.kinematics.chain import ChainError
from ikbench.kinematics.urdf_load import load_urdf_chain, source_files

LIMIT = '<limit lower="-1" upper="1" effort="1" velocity="1"/>'


def _joint(name, parent, child, xyz="0 0 0", kind="revolute", extra=LIMIT, axis="0 0 1"):
    return (f'<joint name="{name}" type="{kind}"><parent link="{parent}"/>'
            f'<child link="{child}"/><origin xyz="{xyz}"/><axis xyz="{axis}"/>{extra}'
            "</joint>")  # fmt: skip


def _robot(*parts, name="r"):
    return f'<robot name="{name}">' + "".join(parts) + "</robot>\n"


LINKS = '<link name="base"/><link name="l1"/><link name="tip"/>'


def _error(path, base="base", tip="tip") -> str:
    with pytest.raises(ChainError) as info:
        load_urdf_chain(str(path), base, tip)
    return str(info.value)


def _write(tmp_path, text, name="r.urdf"):
    path = tmp_path / name
    path.write_text(text)
    return path


# ---------------------------------------------------------------------------- URDF elements
def test_two_joints_of_one_name_are_refused_naming_both(tmp_path):
    """The issue's file: with distinct names the tip is at z = 0.6 m at q = 0 (0.1 + 0.5, as a
    reading from scratch says); with one name given twice it is refused, naming both lines,
    instead of the first joint taking the second's origin (z = 1.0)."""
    distinct = _robot(LINKS, _joint("j1", "base", "l1", "0 0 0.1"),
                      _joint("j2", "l1", "tip", "0 0 0.5", axis="0 1 0"))  # fmt: skip
    chain = load_urdf_chain(str(_write(tmp_path, distinct, "ok.urdf")), "base", "tip")
    np.testing.assert_allclose(chain.fk(np.zeros(2))[:3, 3], [0, 0, 0.6], atol=1e-15)
    np.testing.assert_allclose(chain.fk([0.3, -0.7]), reference_fk(distinct, "base", "tip",
                               [0.3, -0.7]), atol=1e-14)  # fmt: skip
    lines = "\n".join(
        ['<robot name="dup">', LINKS, _joint("j", "base", "l1", "0 0 0.1"),
         _joint("j", "l1", "tip", "0 0 0.5", axis="0 1 0"), "</robot>"]
    )  # fmt: skip
    message = _error(_write(tmp_path, lines))
    one_line(message, str(tmp_path / "r.urdf"), "<joint name='j'> (line 4) repeats the name of "
             "the <joint> on line 3")  # fmt: skip


def test_two_links_of_one_name_are_refused(tmp_path):
    text = _robot('<link name="base"/>\n<link name="tip"/>\n<link name="base"/>',
                  _joint("j1", "base", "tip"))  # fmt: skip
    one_line(_error(_write(tmp_path, text)), "<link name='base'> (line 3) repeats the name of "
             "the <link> on line 1")  # fmt: skip


@pytest.mark.parametrize(
    "joint, fragment",
    [
        (_joint("j2", "l1", "tip", "0 nan 0.5"),
         "<joint name='j2'> (line 1) <origin xyz> holds a non-finite number"),
        (_joint("j2", "l1", "tip", "0 0 inf"), "<origin xyz> holds a non-finite number"),
        (_joint("j2", "l1", "tip", "0 0 1e9"), "<origin xyz> is farther than 10000 m"),
        (_joint("j2", "l1", "tip", extra='<limit lower="-1" upper="inf"/>'),
         "<joint name='j2' type='revolute'>: <limit upper> is not a finite number (inf)"),
        (_joint("j2", "l1", "tip", extra='<limit lower="nan" upper="1"/>'),
         "<limit lower> is not a finite number (nan)"),
        (_joint("j2", "l1", "tip", extra='<limit lower="-1e308" upper="1e308"/>'),
         "<joint name='j2' type='revolute'>: <limit lower> -1e+308 is beyond +-10000"),
        (_joint("j2", "l1", "tip", kind="prismatic", extra='<limit lower="0" upper="2e4"/>'),
         "<limit upper> 20000 is beyond +-10000 (rad or m"),
    ],
)  # fmt: skip
def test_non_finite_and_absurd_numbers_name_the_file_and_joint(tmp_path, joint, fragment):
    text = _robot(LINKS, _joint("j1", "base", "l1"), joint)
    path = _write(tmp_path, text)
    one_line(_error(path), str(path), fragment)


def test_entities_are_refused_by_what_they_are(tmp_path):
    secret = tmp_path / "secret.txt"
    secret.write_text(SECRET)
    body = _robot(LINKS, _joint("j1", "base", "l1"), _joint("j2", "l1", "tip"), name="&x;")
    external = f'<!DOCTYPE robot [<!ENTITY x SYSTEM "file://{secret}">]>\n{body}'
    one_line(_error(_write(tmp_path, external)), "declares an external entity")
    internal = f'<!DOCTYPE robot [<!ENTITY x "{SECRET}">]>\n{body}'
    one_line(_error(_write(tmp_path, internal)), "declares an entity (<!ENTITY>)")
    one_line(_error(_write(tmp_path, body)), "does not parse as XML: Entity 'x' not defined")


def test_size_and_element_limits_are_named(tmp_path, monkeypatch):
    text = _robot(LINKS, _joint("j1", "base", "l1"), _joint("j2", "l1", "tip"))
    path = _write(tmp_path, text)
    monkeypatch.setattr(urdf_xml, "MAX_URDF_ELEMENTS", 4)
    one_line(_error(path), str(path), "5 elements in <robot>, more than the limit of 4",
             "MAX_URDF_ELEMENTS")  # fmt: skip
    monkeypatch.setattr(urdf_xml, "MAX_URDF_BYTES", 100)
    one_line(_error(path), str(path), "larger than the limit of 100 bytes")


def test_a_fifo_and_a_non_utf8_file_are_refused_without_blocking(tmp_path):
    pipe = fifo(tmp_path / "pipe.urdf")
    with deadline(20):
        one_line(_error(pipe), str(pipe), "a FIFO (named pipe), not a robot file")
    latin = tmp_path / "latin.urdf"
    latin.write_bytes(_robot(LINKS, _joint("j1", "base", "l1")).encode().replace(b"r", b"\xe9"))
    one_line(_error(latin), str(latin), "not UTF-8 text (byte")


def test_a_module_and_a_path_out_of_a_package_are_named():
    with pytest.raises(ChainError) as info:
        load_urdf_chain("os:x.urdf", "a", "b")
    one_line(str(info.value), "os:x.urdf: 'os' is a module, not a package folder")
    with pytest.raises(ChainError) as info:
        load_urdf_chain("ikbench:../../pyproject.toml", "a", "b")
    one_line(str(info.value), "the path leads outside the folder of package 'ikbench'")


def test_100000_links_off_the_chain_are_indexed_not_built(tmp_path, monkeypatch):
    """Only the chain's two joints and three links reach yourdfpy (its model of every other
    link, with its visual, is what took 33 s), and the chain's FK is the file's (read from
    scratch)."""
    import yourdfpy

    chain_part = _robot(LINKS, _joint("j1", "base", "l1", "0 0 0.1"),
                        _joint("j2", "l1", "tip", "0.2 0 0.5", axis="0 1 0"))  # fmt: skip
    off = "".join(
        f'<link name="x{i}"><visual><geometry><box size="1 1 1"/></geometry></visual></link>'
        f'<joint name="jx{i}" type="fixed"><parent link="base"/><child link="x{i}"/>'
        f'<origin xyz="0 0 {i}"/></joint>'
        for i in range(100_000)
    )
    text = chain_part.replace("</robot>", off + "</robot>")
    seen = []
    original = yourdfpy.URDF.load

    def spy(handle, **kwargs):
        seen.append(handle.getvalue())
        return original(handle, **kwargs)

    monkeypatch.setattr(yourdfpy.URDF, "load", spy)
    monkeypatch.setenv("IKBENCH_URDF_MEMO", "")  # no memo: an earlier session's would answer
    chain = load_urdf_chain(str(_write(tmp_path, text)), "base", "tip")
    assert len(seen) == 1 and seen[0].count(b"<link") == 3 and seen[0].count(b"<joint") == 2
    q = [0.4, -1.1]
    np.testing.assert_allclose(chain.fk(q), reference_fk(chain_part, "base", "tip", q),
                               atol=1e-14)  # fmt: skip
    assert len(chain.urdf_text) == len(text)  # the peers still read the whole file


# ---------------------------------------------------------------------------- xacro
XACRO = '<robot xmlns:xacro="http://www.ros.org/wiki/xacro" name="{name}">{body}</robot>\n'
CHAIN = LINKS + _joint("j1", "base", "l1", "0 0 0.1") + _joint("j2", "l1", "tip", "0 0 0.5")


@pytest.fixture
def package(tmp_path):
    """A ROS-style package (package.xml at its root, the robot in urdf/) and, beside it, a
    folder holding a secret."""
    root = tmp_path / "arm_description"
    (root / "urdf").mkdir(parents=True)
    (root / "package.xml").write_text("<package/>")
    outside = tmp_path / "outside"
    outside.mkdir()
    (outside / "secret.yaml").write_text(f"name: {SECRET}\n")
    (outside / "inc.xacro").write_text(XACRO.format(name="x", body=f"<!-- {SECRET} -->"))
    return root


def _xacro(package, body, name="arm", file="arm.urdf.xacro"):
    path = package / "urdf" / file
    path.write_text(XACRO.format(name=name, body=body))
    return path


def test_a_xacro_inside_its_package_expands_with_its_includes_and_yaml(package):
    (package / "urdf" / "name.yaml").write_text("name: arm7\n")
    (package / "common.xacro").write_text(XACRO.format(name="c", body=CHAIN))
    path = _xacro(package, '<xacro:include filename="../common.xacro"/>',
                  name="${load_yaml('name.yaml')['name']}")  # fmt: skip
    chain = load_urdf_chain(str(path), "base", "tip")
    assert chain.name == "arm7" and chain.joint_names == ("j1", "j2")
    files = {f.name for f in source_files(str(path))}
    assert files == {"arm.urdf.xacro", "common.xacro", "name.yaml"}


@pytest.mark.parametrize(
    "body, name, fragment",
    [
        (CHAIN, "${load_yaml('../../outside/secret.yaml')['name']}",
         "outside/secret.yaml: outside the robot's package folder (not read)"),
        ('<xacro:include filename="../../outside/inc.xacro"/>' + CHAIN, "arm",
         "outside/inc.xacro: outside the robot's package folder (not read)"),
        ('<xacro:include filename="../../outside/*.xacro"/>' + CHAIN, "arm",
         "outside/*.xacro: outside the robot's package folder"),
        ('<xacro:include filename="$(find outside)/inc.xacro"/>' + CHAIN, "arm",
         "$(find outside): no package folder of that name"),
        (CHAIN, "$(env IKBENCH_TEST_SECRET)",
         "$(env IKBENCH_TEST_SECRET): a robot file may not read environment variables"),
    ],
)  # fmt: skip
def test_xacro_reads_nothing_outside_its_package(package, monkeypatch, body, name, fragment):
    monkeypatch.setenv("IKBENCH_TEST_SECRET", SECRET)
    path = _xacro(package, body, name=name)
    one_line(_error(path), str(path), "xacro could not expand it", fragment)


def test_a_symlink_out_of_the_package_and_a_fifo_in_it_are_not_read(package):
    os.symlink(package.parent / "outside" / "inc.xacro", package / "urdf" / "link.xacro")
    path = _xacro(package, '<xacro:include filename="link.xacro"/>' + CHAIN)
    one_line(_error(path), "link.xacro: outside the robot's package folder (not read)")
    fifo(package / "urdf" / "pipe.xacro")
    path = _xacro(package, '<xacro:include filename="pipe.xacro"/>' + CHAIN, file="b.xacro")
    with deadline(20):
        one_line(_error(path), "pipe.xacro: not a regular file (not read)")


def test_optenv_gives_its_default_whatever_the_environment(package, monkeypatch):
    monkeypatch.setenv("IKBENCH_TEST_SECRET", SECRET)
    path = _xacro(package, CHAIN, name="$(optenv IKBENCH_TEST_SECRET fallback)")
    assert load_urdf_chain(str(path), "base", "tip").name == "fallback"


def test_a_xacro_that_never_finishes_stops_at_the_time_limit(package, monkeypatch):
    monkeypatch.setattr(xacro_expand, "XACRO_TIME_S", 2.0)
    path = _xacro(package, CHAIN, name="${9**9**9}")
    with deadline(30):
        one_line(_error(path), str(path), "stopped at its time limit of 2 s", "XACRO_TIME_S")


def test_a_xacro_that_asks_for_10_gb_stops_at_the_memory_limit(package, monkeypatch):
    monkeypatch.setattr(xacro_expand, "XACRO_MEMORY_BYTES", 256 * 2**20)
    path = _xacro(package, CHAIN, name="${'a'*10**10}")
    one_line(_error(path), str(path), "stopped at its memory limit of 256 MiB",
             "XACRO_MEMORY_BYTES")  # fmt: skip


def test_without_a_package_xml_the_files_folder_is_the_package(tmp_path):
    folder = tmp_path / "loose" / "urdf"
    folder.mkdir(parents=True)
    (tmp_path / "loose" / "common.xacro").write_text(XACRO.format(name="c", body=CHAIN))
    path = folder / "arm.xacro"
    path.write_text(XACRO.format(name="arm", body='<xacro:include filename="../common.xacro"/>'))
    one_line(_error(path), "common.xacro: outside the robot's package folder")
    (tmp_path / "loose" / "package.xml").write_text("<package/>")
    path.write_text(XACRO.format(name="arm2", body='<xacro:include filename="../common.xacro"/>'))
    assert load_urdf_chain(str(path), "base", "tip").joint_names == ("j1", "j2")


def test_a_joint_with_two_children_or_two_axes_is_refused(tmp_path):
    """Found by the fuzz test: a joint with a second <child> was taken as the parent of the
    tip through it (the tip read by its second child, yourdfpy and others read the first)."""
    second_child = _joint("j2", "l1", "x").replace("</joint>", '<child link="tip"/></joint>')
    two_children = _robot(LINKS + '<link name="x"/>', _joint("j1", "base", "l1"), second_child)
    one_line(_error(_write(tmp_path, two_children)), "<joint name='j2'> (line 1) needs exactly "
             "one <child link=...> (has 2 <child>)")  # fmt: skip
    second_parent = _joint("j2", "l1", "tip").replace("</joint>", '<parent link="x"/></joint>')
    two_parents = _robot(LINKS + '<link name="x"/>', _joint("j1", "base", "l1"), second_parent)
    one_line(_error(_write(tmp_path, two_parents)), "<joint name='j2'> (line 1) needs exactly "
             "one <parent> and one <child> (has 2 and 1)")  # fmt: skip
    second_axis = _joint("j2", "l1", "tip").replace("</joint>", '<axis xyz="1 0 0"/></joint>')
    two_axes = _robot(LINKS, _joint("j1", "base", "l1"), second_axis)
    one_line(_error(_write(tmp_path, two_axes)), "<joint name='j2'> (line 1) has more than one "
             "<axis>")  # fmt: skip
