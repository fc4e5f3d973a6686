"""Test sessions on one machine never share a ROS domain (moto_brake_ros.testing)."""
import subprocess
import sys


def test_a_leased_domain_is_not_given_to_another_process():
    from moto_brake_ros.testing import lease_domain, release_domain

    mine = lease_domain(210, 211)
    other = subprocess.run(
        [sys.executable, "-c", "from moto_brake_ros.testing import lease_domain; "
         "print(lease_domain(210, 211))"], capture_output=True, text=True, check=True)
    assert int(other.stdout) == ({210, 211} - {mine}).pop()
    release_domain(mine)
    again = subprocess.run(
        [sys.executable, "-c", "from moto_brake_ros.testing import lease_domain; "
         f"print(lease_domain({mine}, {mine}))"], capture_output=True, text=True, check=True)
    assert int(again.stdout) == mine


def test_a_full_range_is_refused_with_a_message():
    from moto_brake_ros.testing import lease_domain, release_domain

    mine = lease_domain(212, 212)
    try:
        other = subprocess.run(
            [sys.executable, "-c", "from moto_brake_ros.testing import lease_domain; "
             "lease_domain(212, 212)"], capture_output=True, text=True)
        assert other.returncode != 0 and "held by another process" in other.stderr
    finally:
        release_domain(mine)


def test_a_process_does_not_get_back_the_domain_it_just_gave_up():
    from moto_brake_ros.testing import lease_domain, release_domain

    first = lease_domain(213, 215)
    release_domain(first)
    second = lease_domain(213, 215)
    release_domain(second)
    assert second != first
