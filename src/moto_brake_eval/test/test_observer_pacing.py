"""A lockstep run waits for the recorder instead of outrunning it (ObserverProgress).

The recorder is stopped (SIGSTOP) for 3 s in the middle of an emergency stop: a lockstep
graph runs thousands of samples a second, so without back-pressure it could get more than
the topics' history depth (5000 samples) ahead and DDS would drop messages for the
recorder. With the recorder's progress reports the simulator holds at ``observer_lead``
samples ahead (counted in ``observer_holds``), and the bag holds every message the
simulator says it sent (the recorder's own completeness check, exit 0). A recorder
killed mid-run is dropped after ``observer_timeout`` and the run still finishes.
"""
import contextlib
import signal

from graph_run import spin_until
from moto_brake_eval.launch import RUN_TOPICS, all_subscribed
from moto_brake_ros import runner
from test_lockstep_processes import probed_run

SCENARIO = "emergency_dry_asphalt"
TOPICS = [f"/moto/{t}" for t in RUN_TOPICS] + ["/clock"]


@contextlib.contextmanager
def recorded_run(rclpy_context, processes, bag, simulator_params):
    """The graph and a recorder; started once the recorder has subscribed to the run's
    topics (as ``launch --record`` waits for it): (executor, collector, recorder)."""
    recorder = processes.start_node("recorder", "moto_brake_eval", "recorder",
                                    ["-o", str(bag), "--ros-args", "-p", "use_sim_time:=true"])
    with probed_run(rclpy_context, processes, "fs_sosm",
                    {"scenario": SCENARIO, "extra_subscribers": 2, **simulator_params},
                    ready=lambda node: (lambda: all_subscribed(node, TOPICS, "recorder"),
                                        "the recorder's subscriptions")) as (
            executor, _node, collector):
        yield executor, collector, recorder


def test_a_stopped_recorder_holds_the_run_and_loses_nothing(rclpy_context, processes, tmp_path):
    bag = tmp_path / "bag"
    # a lead short enough that a 3 s stop holds the run however slowly this machine runs
    # it; the shipped lead (2000) only has to stay below the topics' depth (5000)
    with recorded_run(rclpy_context, processes, bag, {"observer_lead": 50,
                                                      "observer_timeout": 600.0}) as (
            executor, collector, recorder):
        spin_until(executor, lambda: len(collector.truth) > 500, 120, "500 samples")
        recorder.send(signal.SIGSTOP)
        runner.spin_until(executor, lambda: False, timeout=3.0)  # the fault: 3 s stopped
        recorder.send(signal.SIGCONT)
        spin_until(executor, collector.finished, 300, "the run to finish")
    status = collector.status[-1]
    assert status.state == status.STATE_FINISHED, status.message
    assert status.observer_holds > 0
    assert recorder.stop() == 0, recorder.log()[-3000:]
    from moto_brake_eval.bag.reader import bag_info

    info = bag_info(bag)
    assert not info.problems, info.problems
    from moto_brake_eval.bag.reader import read_messages

    samples = [m.message.sample for m in read_messages(bag, ["/moto/wheel_speeds"])]
    # every sample once, the final state's excepted (it goes out as ground truth only:
    # run_completeness); sample 0 more than once only where the start handshake sent it
    # again (docs/ros-interface.md, "The start of a lockstep run")
    assert sorted(set(samples)) == list(range(status.sample))
    assert len(samples) - status.sample == samples.count(0) - 1


def test_a_dead_recorder_is_dropped_and_the_run_finishes(rclpy_context, processes, tmp_path):
    with recorded_run(rclpy_context, processes, tmp_path / "bag",
                      {"observer_lead": 100, "observer_timeout": 1.0}) as (
            executor, collector, recorder):
        spin_until(executor, lambda: len(collector.truth) > 500, 120, "500 samples")
        recorder.send(signal.SIGKILL)
        spin_until(executor, collector.finished, 300, "the run to finish")
    status = collector.status[-1]
    assert status.state == status.STATE_FINISHED, status.message
    simulator = next(p for p in processes.processes if p.name == "simulator")
    assert "reported no progress" in simulator.log()
