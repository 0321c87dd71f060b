"""Config files from strangers (issue 33): alias and merge-key bombs and recursive aliases
refused by their expanded size before anything walks them (the bombs run in a child process
with a 256 MiB address space, so a regression fails with MemoryError instead of eating the
machine), schema messages built from a bounded view of the value, and files that are not
UTF-8, too large or not regular files."""

from __future__ import annotations

import json
import os

import pytest
import yaml

from hostile import deadline, fifo, one_line, run_limited
from ikbench import yaml_bounds
from ikbench.config import ConfigError, load_yaml, validate_config

LOLS = ", ".join(['"lol"'] * 9)
BOMB = "".join(
    [f"l0: &l0 [{LOLS}]\n"]
    + [f"l{k}: &l{k} [{', '.join([f'*l{k - 1}'] * 9)}]\n" for k in range(1, 8)]
    + [f"robot:\n  name: &l8 [{', '.join(['*l7'] * 9)}]\n"]
)  # 9**9 = 387,420,489 strings once expanded; 8 lines as written


def _child(code: str) -> dict:
    """The JSON a child with 256 MiB prints (its code must print one JSON object)."""
    done = run_limited(code, memory_mb=256, timeout=120)
    assert done.returncode == 0, done.stderr[-2000:]
    return json.loads(done.stdout)


def test_an_alias_bomb_is_refused_by_its_expanded_size_naming_the_key(tmp_path):
    """The first key whose value expands past the limit: l6 (9**7 > 1,000,000)."""
    path = tmp_path / "bomb.yaml"
    path.write_text(BOMB)
    answer = _child(f"""
        import json, time
        from ikbench.config import ConfigError, load_yaml
        start = time.perf_counter()
        try:
            load_yaml({str(path)!r}); print(json.dumps({{"loaded": True}}))
        except ConfigError as exc:
            print(json.dumps({{"error": str(exc), "s": time.perf_counter() - start}}))
    """)
    one_line(answer["error"], str(path), "config key l6: expands to more than 1,000,000 values",
             "MAX_YAML_VALUES")  # fmt: skip


def test_the_same_bomb_parsed_elsewhere_is_refused_by_the_schema_check():
    """A config parsed by another YAML loader (Snakemake's, for --configfile or --config):
    the values share the repeated lists, and validate_config refuses them, naming the key,
    before jsonschema formats the value into a message (what took 111 s and 2 GB)."""
    answer = _child(f"""
        import json, yaml
        from ikbench.config import ConfigError, validate_config
        document = yaml.safe_load({BOMB!r})
        del document["l6"], document["l7"]
        try:
            validate_config(document); print(json.dumps({{"valid": True}}))
        except ConfigError as exc:
            print(json.dumps({{"error": str(exc)}}))
    """)
    one_line(answer["error"], "config key robot.name: expands to more than 1,000,000 values")


def test_a_merge_key_bomb_and_a_recursive_alias_are_refused(tmp_path):
    """Merge keys are copied by PyYAML's constructor (so the nodes are measured before it
    runs): each level merges the one below twice."""
    levels = ["m0: &m0 {" + ", ".join(f"k{i}: {i}" for i in range(8)) + "}"]
    levels += [f"m{k}: &m{k} {{<<: [*m{k - 1}, *m{k - 1}], own{k}: {k}}}" for k in range(1, 24)]
    merge = tmp_path / "merge.yaml"
    merge.write_text("\n".join(levels) + "\n")
    recursive = tmp_path / "recursive.yaml"
    recursive.write_text("robot: &r {name: [*r]}\n")
    answer = _child(f"""
        import json
        from ikbench.config import ConfigError, load_yaml
        out = {{}}
        for name in ("merge", "recursive"):
            try:
                load_yaml({str(tmp_path)!r} + f"/{{name}}.yaml"); out[name] = "loaded"
            except ConfigError as exc:
                out[name] = str(exc)
        print(json.dumps(out))
    """)
    one_line(answer["merge"], "expands to more than 1,000,000 values")
    one_line(answer["recursive"], str(recursive), "a value contains itself")


def test_the_bound_counts_every_alias_written_out():
    """An independent count: the expanded document of BOMB's first three lines as plain
    YAML without aliases (json round trip) has as many values as the bound counts."""
    text = "".join(BOMB.splitlines(keepends=True)[:3])
    expanded = json.loads(json.dumps(yaml.safe_load(text)))

    def count(value):
        if isinstance(value, dict):
            return 1 + sum(1 + count(v) for v in value.values())
        if isinstance(value, list):
            return 1 + sum(count(v) for v in value)
        return 1

    total = count(expanded)
    l0 = 1 + 9  # a list of nine strings
    l1 = 1 + 9 * l0
    assert total == 1 + 3 + l0 + l1 + (1 + 9 * l1)  # the root, three keys, three lists
    assert yaml_bounds.size_problem(expanded, limit=total) is None
    assert yaml_bounds.size_problem(yaml.safe_load(text), limit=total) is None
    assert "expands to more than" in yaml_bounds.size_problem(yaml.safe_load(text),
                                                              limit=total - 1)  # fmt: skip


def test_a_long_value_is_quoted_in_a_bounded_view(config):
    cfg = {**config, "robot": {**config["robot"], "name": list(range(100_000))}}
    with pytest.raises(ConfigError) as info:
        validate_config(cfg)
    message = one_line(str(info.value), "config key robot.name:", "[0, 1, 2, 3, ...]", "type")
    assert len(message) < 300


def test_non_utf8_large_and_non_regular_config_files_are_named(tmp_path, monkeypatch):
    latin = tmp_path / "latin.yaml"
    latin.write_bytes(b"robot:\n  name: caf\xe9\n")
    with pytest.raises(ConfigError) as info:
        load_yaml(latin)
    one_line(str(info.value), "latin.yaml: not UTF-8 text (byte 0xe9 at offset 18)")
    pipe = fifo(tmp_path / "pipe.yaml")
    with deadline(20), pytest.raises(ConfigError) as info:
        load_yaml(pipe)
    one_line(str(info.value), "pipe.yaml: a FIFO (named pipe), not a config file")
    with pytest.raises(ConfigError) as info:
        load_yaml(tmp_path)
    one_line(str(info.value), ": a directory, not a config file")
    monkeypatch.setattr(yaml_bounds, "MAX_YAML_BYTES", 10)
    with pytest.raises(ConfigError) as info:
        load_yaml(latin)
    one_line(str(info.value), "latin.yaml: the config file is larger than the limit of 10 bytes")


def test_deeply_nested_values_are_refused(tmp_path):
    path = tmp_path / "deep.yaml"
    path.write_text("robot: " + "[" * 5000 + "]" * 5000 + "\n")
    with pytest.raises(ConfigError) as info:
        load_yaml(path)
    one_line(str(info.value), "deep.yaml", "nested too deeply")
    assert os.path.getsize(path) < yaml_bounds.MAX_YAML_BYTES
