"""spinwing.demo: the demo of `spinwing demo` from Python, its files the CLI's bytes."""

import pathlib

import pytest

import spinwing


def _tree(root: pathlib.Path) -> dict:
    return {str(p.relative_to(root)): p.read_bytes() for p in sorted(root.rglob("*")) if p.is_file()}


def test_demo_is_the_cli_s(cli, tmp_path):
    """A shortened demo (0.05 s a run) from Python and from the command line: the same files,
    byte for byte (videos, index and all), the index the one returned, every file it lists
    there and linked from it."""
    with pytest.warns(spinwing.SpinwingWarning):
        d = spinwing.demo(tmp_path / "py", duration=0.05)
    cli("demo", "--duration", 0.05, "--out", tmp_path / "cli")
    mine, theirs = _tree(tmp_path / "py"), _tree(tmp_path / "cli")
    assert sorted(mine) == sorted(theirs)
    for name, data in mine.items():
        assert data == theirs[name], name
    assert d["index"] == tmp_path / "py" / "README.md"
    listed = {str(f["path"].relative_to(tmp_path / "py")) for f in d["files"]}
    assert listed <= set(mine) and len(listed) == len(d["files"]), "each file listed once"
    for f in d["files"]:
        assert f["path"].is_file() and f["what"], f
        assert f"]({f['path'].relative_to(tmp_path / 'py')})" in d["index"].read_text()


def test_demo_refuses_a_bad_duration_by_name(tmp_path):
    """A duration the runs cannot take is refused before anything is written."""
    for bad in (-1.0, 0.0, float("nan"), 1e9):
        with pytest.raises(ValueError, match="duration"):
            spinwing.demo(tmp_path / "bad", duration=bad)
    with pytest.raises(TypeError):
        spinwing.demo(tmp_path / "bad", duration="long")  # type: ignore[arg-type]
    assert not (tmp_path / "bad").exists()
