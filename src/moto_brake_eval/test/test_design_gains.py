"""`moto-brake design-gains`: bounds from the model over the file's envelope, a certificate
per region (reported, not refused), stated bounds that contradict the model refused, and
the certified-D table of docs/control.md as the command computes it."""
import re
from pathlib import Path

import pytest

from moto_brake_control.config import load_controller_config, resolve_config_path
from moto_brake_eval.cli import main
from moto_brake_eval.commands.design_gains import DOCS_TABLE, certified_table

ROOT = Path(__file__).resolve().parents[3]


def run(capsys, *argv):
    code = main([str(a) for a in argv])
    out = capsys.readouterr()
    assert "Traceback" not in out.err
    return code, out.out, out.err.strip()


@pytest.mark.parametrize("name", DOCS_TABLE)
def test_a_shipped_file_states_its_envelope_and_no_fitted_bounds(name):
    cfg = load_controller_config(name)
    assert cfg.design_envelope.slip_rate == (1.0,)
    assert all(not (w.G1 or w.G2 or w.F) for w in (cfg.front, cfg.rear))


def test_the_shipped_gains_are_reported_uncertified_for_D_1_not_refused(capsys):
    code, out, err = run(capsys, "design-gains", "fs_sosm")
    assert code == 0 and not err
    assert "fs_sosm: (17) over the design envelope (roads dry_asphalt, slips [0, 0.25], " \
           "|dlambda/dt| <= 1 1/s): certified front regions none; rear regions none" in out
    line = next(x for x in out.splitlines() if x.startswith("fs_sosm.front.V[3] = "))
    assert re.fullmatch(r"fs_sosm.front.V\[3\] = \S+ not certified: \(17\) needs V > \S+ at "
                        r"D = 1 1/s \(region 3, 3-10 m/s: .*\); certified up to D = \S+ 1/s",
                        line), line
    assert run(capsys, "design-gains", "fs_sosm", "--require-certified")[0] == 1


def test_an_envelope_thin_enough_certifies_every_region(capsys):
    # the certified D of the table is the boundary: below it every region holds
    d = min(float(x) for x in re.findall(r"\| ([0-9.e-]+)", certified_table(["gs_sosm"])))
    code, out, _ = run(capsys, "design-gains", "gs_sosm", "--slip-rate", d * 0.9,
                       "--require-certified")
    assert code == 0 and "not certified" not in out
    assert run(capsys, "design-gains", "gs_sosm", "--slip-rate", d * 1.2,
               "--require-certified")[0] == 1


def test_a_file_with_bounds_fitted_to_its_gains_is_refused_in_one_line(capsys, tmp_path):
    text = resolve_config_path("sosm").read_text()
    fitted = tmp_path / "fitted.yaml"   # the layout of the files before: F fitted, D = 0.055
    fitted.write_text(text.replace("    alpha_star: [0.45]\n", "    alpha_star: [0.45]\n"
                                   "    G1: [0.00934375]\n    G2: [0.01495]\n    F: [14.9456]\n"))
    for argv in (("design-gains", "sosm", "--config", fitted),
                 ("simulate", "paper_steps", "--offline", "--config", fitted),
                 ("launch", "paper_steps", "--controller", fitted)):  # before a process starts
        code, _, err = run(capsys, *argv)
        assert code == 2 and len(err.splitlines()) == 1
        assert "sosm.rear.F[0] = 14.9456 is below the model's bound " in err
    consistent = tmp_path / "consistent.yaml"   # stated bounds that hold for the model load
    consistent.write_text(text.replace("    alpha_star: [0.45]\n", "    alpha_star: [0.45]\n"
                                       "    G1: [0.009]\n    G2: [0.015]\n    F: [300.0]\n"))
    assert run(capsys, "design-gains", "sosm", "--config", consistent)[0] == 0


def test_an_unknown_road_in_the_envelope_is_one_line(capsys):
    code, _, err = run(capsys, "design-gains", "sosm", "--roads", "dry_asphalt,moon")
    assert code == 2 and "design_envelope.roads: 'moon' is not a road of the model" in err


def test_the_docs_table_is_the_one_the_command_computes():
    doc = (ROOT / "docs" / "control.md").read_text()
    block = doc.split("<!-- generated: certified D -->\n")[1].split("<!-- end generated -->")[0]
    assert block.strip() == certified_table(), "run python scripts/certified_d.py"


def test_a_proposal_written_for_an_envelope_loads_and_is_certified_for_it(capsys, tmp_path):
    out = tmp_path / "proposed.yaml"
    code, _, err = run(capsys, "design-gains", "gs_sosm", "--propose", "--slip-rate", "0.01",
                       "--write", out)
    assert code == 0, err
    cfg = load_controller_config(out)
    assert cfg.design_envelope.slip_rate == (0.01,) and not cfg.front.F
    assert run(capsys, "design-gains", "gs_sosm", "--config", out, "--require-certified")[0] == 0
