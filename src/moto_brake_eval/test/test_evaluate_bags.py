"""Recorded lockstep runs: evaluate gives the offline figures, replay-check catches a gain
change, the reference bag holds up, broken inputs get a clear error."""
import json
from pathlib import Path

import pytest

from harness import moto_brake as cli
from moto_brake_eval.closed_loop import run_offline
from moto_brake_eval.launch import launch
from moto_brake_eval.metrics import evaluate

ROOT = Path(__file__).resolve().parents[3]


@pytest.fixture(scope="module")
def recorded(tmp_path_factory):
    """One paper_steps run with GS-SOSM, recorded by `moto-brake launch` (4 processes)."""
    bag = tmp_path_factory.mktemp("runs") / "gs_sosm"
    result = launch("paper_steps", "gs_sosm", record=bag, progress=None,
                    log_dir=bag.parent / "logs")
    assert result.exit_code == 0, result.report()
    return bag




def test_evaluate_reproduces_the_offline_figures(recorded, tmp_path):
    out = cli("evaluate", recorded, "--json", tmp_path / "f.json", "--plots", tmp_path / "plots")
    assert out.returncode == 0, out.stderr
    bag_figures = json.loads((tmp_path / "f.json").read_text())["runs"][0]
    offline = evaluate(run_offline("paper_steps", "gs_sosm"))
    for key in ("rmse_front", "rmse_rear", "stop_distance_m", "lock_time_front_s",
                "lock_time_rear_s", "rear_lift_time_s", "region_switches",
                "torque_ripple_front", "torque_ripple_rear"):
        assert bag_figures[key] == offline[key], key
    assert bag_figures["stop_time_s"] == pytest.approx(offline["stop_time_s"], abs=1e-9)
    assert bag_figures["controller"] == "gs_sosm" and bag_figures["jnorm"]["front"] == 100.0
    for name in ("fig3_front.png", "fig3_rear.png", "fig4_jnorm.png"):
        png = (tmp_path / "plots" / name).read_bytes()
        assert png.startswith(b"\x89PNG") and len(png) > 20_000, name
    assert "gs_sosm" in out.stdout and "J_s front" in out.stdout


def test_replay_check_passes_and_catches_a_gain_change(recorded):
    same = cli("replay-check", recorded)
    assert same.returncode == 0, same.stdout + same.stderr
    assert same.stdout.count("all identical") == 2
    changed = cli("replay-check", recorded, "--wheel", "front", "--set",
                  "front.V=[12000.0, 12000.0, 12000.0, 12000.0]")
    assert changed.returncode == 1
    assert "DIVERGED" in changed.stdout and "sample" in changed.stdout


def test_a_run_carries_setpoints_where_they_change_and_clock_at_its_period(recorded):
    from moto_brake_eval.bag.reader import read_messages
    from moto_brake_sim.scenario import load_scenario

    scenario = load_scenario("paper_steps")
    got = {"/clock": [], "/moto/slip_setpoint/front": [], "/moto/wheel_speeds": []}
    for item in read_messages(recorded, topics=sorted(got)):
        got[item.topic].append(item.message)
    samples = len(got["/moto/wheel_speeds"])
    # /clock every 10 ms of sim time (clock_period), i.e. every 10th sample
    assert [m.clock.nanosec for m in got["/clock"][:3]] == [0, 10_000_000, 20_000_000]
    assert len(got["/clock"]) == pytest.approx(samples / 10, abs=1)
    # one set-point per step of the staircase, spans back to back, each the profile's value
    spans = got["/moto/slip_setpoint/front"]
    assert 4 <= len(spans) <= 6
    assert spans[0].sample == 0
    for a, b in zip(spans, spans[1:]):
        assert b.sample == a.last_sample + 1 and b.slip != a.slip
    for m in spans:
        assert m.slip == scenario.setpoint_f(m.sample * scenario.dt)
        assert m.slip == scenario.setpoint_f(min(m.last_sample, samples - 1) * scenario.dt)


def test_evaluate_refuses_a_bag_that_is_not_a_run(tmp_path):
    out = cli("evaluate", tmp_path / "nothing-here")
    assert out.returncode == 2 and "Traceback" not in out.stderr
    assert "nothing-here" in out.stderr


REFERENCE = ROOT / "bags" / "reference" / "fs_sosm_reference_steps"


def test_evaluate_refuses_a_lockstep_bag_that_lost_samples(tmp_path):
    """A subscriber slower than a lockstep run loses messages; figures over the rest would
    look plausible and be wrong, so the bag is refused, naming topic and samples."""
    from moto_brake_eval.bag.reader import read_raw, stored_typestores
    from moto_brake_eval.bag.writer import SplitBagWriter

    lossy = tmp_path / "lossy"
    typestores = stored_typestores(REFERENCE)   # the layout the reference was recorded in
    with SplitBagWriter(lossy) as writer:
        conns = {}
        for m in read_raw(REFERENCE):
            if m.topic == "/moto/controller_state/rear" and \
                    300 <= typestores[m.topic].deserialize_cdr(m.data, m.msgtype).sample < 310:
                continue
            if m.topic not in conns:
                conns[m.topic] = writer.add_connection(m.topic, m.msgtype,
                                                       typestore=typestores[m.topic])
            writer.write(conns[m.topic], m.timestamp_ns, m.data)
    out = cli("evaluate", lossy)
    assert out.returncode == 2 and "Traceback" not in out.stderr
    assert "/moto/controller_state/rear lacks 10 of the samples 0.." in out.stderr
    assert "[300, 301, 302, 303, 304]" in out.stderr


def test_reference_bag_is_small_and_complete():
    size = sum(p.stat().st_size for p in REFERENCE.iterdir())
    assert size <= 2 * 2**20
    out = cli("info", REFERENCE)
    assert out.returncode == 0
    for topic in ("/moto/wheel_speeds", "/moto/controller_config/front", "/moto/vehicle_state"):
        assert topic in out.stdout


def test_replay_check_passes_on_the_reference_bag_and_flags_a_gain_change():
    """The regression check: today's controller reproduces the recorded commands."""
    same = cli("replay-check", REFERENCE)
    assert same.returncode == 0, same.stdout + same.stderr
    assert "front: 1200 commands replayed, all identical" in same.stdout
    changed = cli("replay-check", REFERENCE, "--set", "rear.alpha_star=[0.4, 0.45, 0.28, 0.1]")
    assert changed.returncode == 1 and "rear: DIVERGED" in changed.stdout
    assert "front: 1200 commands replayed, all identical" in changed.stdout


def test_evaluating_the_reference_bag_matches_the_offline_run(tmp_path):
    out = cli("evaluate", REFERENCE, "--json", tmp_path / "ref.json")
    assert out.returncode == 0, out.stderr
    figures = json.loads((tmp_path / "ref.json").read_text())["runs"][0]
    offline = evaluate(run_offline("reference_steps", "fs_sosm"))
    assert figures["scenario"] == "reference_steps"
    for key in ("rmse_front", "rmse_rear", "stop_distance_m", "region_switches"):
        assert figures[key] == offline[key], key


def test_every_recorded_message_carries_its_rep105_frame(recorded):
    """Vehicle-level messages in base_link, per-wheel ones in their wheel's frame."""
    from moto_brake_eval.bag.reader import read_messages

    frames: dict[str, set] = {}
    for item in read_messages(recorded):
        header = getattr(item.message, "header", None)
        if header is not None:
            frames.setdefault(item.topic, set()).add(header.frame_id)
    expected = {"/moto/wheel_speeds": "base_link", "/moto/vehicle_speed": "base_link",
                "/moto/vehicle_state": "base_link", "/moto/status": "base_link",
                "/moto/imu": "base_link"}
    for wheel in ("front", "rear"):
        for kind in ("slip_setpoint", "brake_torque", "controller_state"):
            expected[f"/moto/{kind}/{wheel}"] = f"{wheel}_wheel"
    assert frames == {topic: {frame} for topic, frame in expected.items()}
