"""Loopback by default: the project's Fast DDS profile keeps every socket of a node on
127.0.0.1, checked with ``ss`` on a running node process."""
import ipaddress
import os
import select
import shutil
import subprocess
import sys

import pytest

from moto_brake_ros import ros_env

NODE = """
import rclpy
from std_msgs.msg import String
rclpy.init()
node = rclpy.create_node("loopback_probe")
pub = node.create_publisher(String, "loopback_probe", 10)
sub = node.create_subscription(String, "loopback_probe_back", lambda m: None, 10)
print("ready", flush=True)
while rclpy.ok():
    rclpy.spin_once(node, timeout_sec=0.1)
"""


def _user_env():
    return {k: v for k, v in os.environ.items()
            if k not in ros_env.PROFILE_VARIABLES + (ros_env.DISCOVERY_RANGE,)}


def test_the_profile_is_used_unless_the_user_names_one_or_a_wider_range():
    env = ros_env.prepare(_user_env())
    assert env["FASTRTPS_DEFAULT_PROFILES_FILE"] == ros_env.loopback_profile()
    assert os.path.isfile(env["FASTRTPS_DEFAULT_PROFILES_FILE"])
    assert env[ros_env.DISCOVERY_RANGE] == "SYSTEM_DEFAULT"
    own = ros_env.prepare({**_user_env(), "FASTRTPS_DEFAULT_PROFILES_FILE": "/my.xml"})
    assert own["FASTRTPS_DEFAULT_PROFILES_FILE"] == "/my.xml"
    assert own[ros_env.DISCOVERY_RANGE] == "LOCALHOST"
    subnet = ros_env.prepare({**_user_env(), ros_env.DISCOVERY_RANGE: "SUBNET"})
    assert "FASTRTPS_DEFAULT_PROFILES_FILE" not in subnet
    assert subnet[ros_env.DISCOVERY_RANGE] == "SUBNET"


def _sockets(pid: int) -> list[tuple[str, str]]:
    """(protocol, local address) of every UDP socket and listening TCP socket of ``pid``."""
    found = []
    for proto, flag in (("udp", "-ulpnH"), ("tcp", "-tlpnH")):
        out = subprocess.run(["ss", flag], capture_output=True, text=True, check=True).stdout
        for line in out.splitlines():
            if f"pid={pid}," in line:
                local = line.split()[3]
                found.append((proto, local.rsplit(":", 1)[0].strip("[]")))
    return found


@pytest.mark.skipif(shutil.which("ss") is None, reason="needs ss (iproute2)")
def test_a_node_listens_on_loopback_only(rclpy_context, executor):
    """What issue 18 found: sockets on 0.0.0.0 and the external interface despite
    LOCALHOST. With the profile: 127.0.0.1 / ::1 only, and no shared memory."""
    from rclpy.node import Node
    from std_msgs.msg import String

    from moto_brake_ros.testing import wait_for_publishers

    env = ros_env.prepare({**_user_env(), "ROS_DOMAIN_ID": os.environ["ROS_DOMAIN_ID"]})
    proc = subprocess.Popen([sys.executable, "-c", NODE], env=env, stdout=subprocess.PIPE,
                            stderr=subprocess.STDOUT, text=True)
    try:
        ready, _, _ = select.select([proc.stdout], [], [], 30)
        assert ready and proc.stdout.readline().strip() == "ready"
        # discovered and matched: its participant has opened what it ever opens
        node = Node("loopback_checker", context=rclpy_context)
        executor.add_node(node)
        sub = node.create_subscription(String, "loopback_probe", lambda m: None, 10)
        wait_for_publishers(executor, sub)
        sockets = _sockets(proc.pid)
        print("ss:", sockets)
        assert sockets, "ss shows no socket of the node"
        outside = [(p, a) for p, a in sockets if not ipaddress.ip_address(a).is_loopback]
        assert not outside, f"sockets beyond loopback: {outside}"
        # no shared-memory transport (a SIGKILLed peer can stop its reception: profile)
        with open(f"/proc/{proc.pid}/maps") as maps:
            segments = {line.split()[-1] for line in maps if "/dev/shm/fastrtps" in line}
        assert not segments, f"shared-memory segments mapped: {sorted(segments)}"
    finally:
        proc.terminate()
        proc.wait(10)


def test_fast_dds_takes_the_whole_profile():
    """Fast DDS reports a profile it cannot parse (a misspelt tag) and goes on without it:
    the writer heartbeat period would silently be its default 3 s again."""
    env = ros_env.child_environment()
    probe = "import rclpy; rclpy.init(); n = rclpy.create_node('profile_probe'); " \
            "from std_msgs.msg import String; n.create_publisher(String, 'profile_probe', 10)"
    out = subprocess.run([sys.executable, "-c", probe], env=env, capture_output=True,
                         text=True, timeout=60)
    assert out.returncode == 0, out.stderr
    assert "XMLPARSER" not in out.stdout + out.stderr, out.stdout + out.stderr
