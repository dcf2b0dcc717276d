"""Every bad argument or input of the ``jaxterra`` command line: exit code 2, one line naming
the option or path, never a traceback (run in-process: ``jaxterra.cli.main``)."""

from __future__ import annotations

import errno
import json

import pytest

from jaxterra.cli import _message, main


def _files(tmp):
    nested = tmp / "nested.json"
    nested.write_text("[" * 100_000 + "]" * 100_000)
    big_rule = tmp / "rule.json"
    from jaxterra.sweep.config import example_config

    cfg = example_config()
    cfg["steady_state"] = {"rule": {"name": "gauss_legendre", "points": 100_000}}
    big_rule.write_text(json.dumps(cfg))
    steps0 = tmp / "steps0.json"
    cfg = example_config()
    cfg["steady_state"] = {"newton_steps": 0}
    steps0.write_text(json.dumps(cfg))
    rows = tmp / "rows.csv"
    with rows.open("w") as fh:
        fh.write("slip,drawbar_pull,load\n")
        fh.write("0.1,100,1500\n" * 2_000_000)
    utf16 = tmp / "utf16.csv"
    utf16.write_bytes("slip,drawbar_pull,load\n0.1,100,1500\n".encode("utf-16"))
    good = tmp / "good.csv"
    good.write_text("slip,drawbar_pull,load\n0.1,100,1500\n0.2,150,1500\n")
    afile = tmp / "afile"
    afile.write_text("x")
    return dict(nested=nested, rule=big_rule, steps0=steps0, rows=rows, utf16=utf16, good=good,
                afile=afile, dir=tmp)


W = ["--wheel", "0.3", "0.15"]
CURVE = ["curve", "--soil", "lete_sand", "--K", "0.01", "--radius", "0.3", "--width", "0.15"]
CASES = [
    # (argv with {placeholders}, text the one line must contain)
    (["fit", "{dir}", *W], "is a directory"),
    (["fit", "{dir}/missing.csv", *W], "does not exist"),
    (["fit", "{rows}", *W], "more than 100000 rows"),
    (["fit", "{utf16}", *W], "utf16.csv"),
    (["fit", "{good}", *W, "--starts", "0"], "--starts"),
    (["fit", "{good}", *W, "--max-iter", "0"], "--max-iter"),
    (["fit", "{good}", *W, "--json-out", "{dir}"], "--json-out"),
    (["fit", "{good}", "--wheel", "nan", "0.15"], "--wheel"),
    ([*CURVE, "--load", "1000", "--out", "{dir}"], "--out"),
    ([*CURVE, "--load", "1000", "--out", "{dir}/no/such/folder/x.csv"], "does not exist"),
    ([*CURVE, "--load", "1000", "--slip-steps", "1000000"], "--slip-steps"),
    ([*CURVE, "--load", "1000", "--slip-steps", "0"], "--slip-steps"),
    ([*CURVE, "--load", "1000", "--slip-max", "1.5"], "--slip-max"),
    ([*CURVE, "--load", "-5"], "load"),
    ([*CURVE, "--load", "inf"], "--load"),
    (["curve", "--soil", "dry_sand", "--radius", "0.3", "--width", "0.15", "--load", "1000"],
     "no published K"),
    (["simulate", "--speed", "nan"], "--speed"),
    (["simulate", "--duration", "1e5"], "--duration"),
    (["simulate", "--save-every", "0"], "--save-every"),
    (["simulate", "--dt", "-1"], "--dt"),
    (["simulate", "--out", "{dir}"], "--out"),
    (["simulate", "--vehicle", "{nested}"], "nested too deeply"),
    (["simulate", "--soil", "no_such_soil"], "no_such_soil"),
    (["sweep", "{nested}"], "nested too deeply"),
    (["sweep", "{rule}", "--out", "{dir}/r"], "steady_state.rule"),
    (["sweep", "{steps0}", "--out", "{dir}/s"], "newton_steps"),
    (["sweep", "{dir}"], "is a directory"),
    (["sweep", "{good}", "--out", "{afile}"], "not valid JSON"),
    (["sweep", "--n-samples", "0", "{good}"], "--n-samples"),
    (["sweep", "--chunk-size", "-1", "{good}"], "--chunk-size"),
    (["demo", "--samples", "0"], "--samples"),
    (["demo", "--out", "{afile}"], "is a file"),
    (["soils", "no_such_soil"], "no_such_soil"),
    (["soils", "--csv", "{dir}"], "--csv"),
    (["curve", "--no-such-option"], "required"),
]


@pytest.fixture(scope="module")
def files(tmp_path_factory):
    return _files(tmp_path_factory.mktemp("bad"))


@pytest.mark.parametrize("argv, expect", CASES, ids=[" ".join(c[0][:3]) + f" #{k}"
                                                     for k, c in enumerate(CASES)])
def test_bad_argument_is_one_line_exit_2(argv, expect, files, capsys):
    argv = [a.format(**{k: str(v) for k, v in files.items()}) for a in argv]
    try:
        code = main(argv)
    except SystemExit as exc:  # argparse refusals
        code = exc.code
    err = capsys.readouterr().err
    lines = [ln for ln in err.strip().splitlines() if ln.strip()]
    assert code == 2, err
    assert len(lines) == 1, err
    assert "Traceback" not in err and "error:" in lines[0]
    assert expect in lines[0], lines[0]


@pytest.mark.parametrize("exc, expect", [
    (OSError(errno.ENOSPC, "No space left on device", "out/summary.json"),
     "out/summary.json: no space left on the device"),
    (PermissionError(errno.EACCES, "Permission denied", "/ro/x.csv"),
     "/ro/x.csv: Permission denied"),
    (MemoryError(), "not enough memory"),
    (RecursionError(), "nested too deeply"),
])
def test_system_errors_become_one_line(exc, expect):
    # a full or read-only disk (root ignores permissions, so these are raised directly)
    text, code = _message(exc)
    assert code == 2 and expect in text and "\n" not in text


def test_full_disk_during_a_write_is_one_line(monkeypatch, capsys, tmp_path):
    import jaxterra.cli._common as common

    def full(path, text):
        raise OSError(errno.ENOSPC, "No space left on device", path)

    monkeypatch.setattr(common, "write_text", full)
    import jaxterra.cli.soils as soils

    monkeypatch.setattr(soils, "write_text", full)
    code = main(["soils", "--csv", str(tmp_path / "s.csv")])
    err = capsys.readouterr().err.strip().splitlines()
    assert code == 2 and len(err) == 1 and "no space left" in err[0] and "s.csv" in err[0]
