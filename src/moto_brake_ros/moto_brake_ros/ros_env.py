"""The one place that prepares the environment of every ROS process moto-brake starts.

DDS stays on this host. rmw reads the environment when the context is initialised, so a
node's ``main`` calls :func:`prepare` before ``rclpy.init``, and anything that spawns a
process passes :func:`child_environment` to it. No ROS import here: the offline tools use
it too.

- ``ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST`` unless the user chose a range. That alone
  limits discovery, not the sockets: rmw_fastrtps's LOCALHOST adds a UDPv4 transport on
  every interface (its sockets bind 0.0.0.0 and the external address).
- So unless the user names a Fast DDS profile of their own (``FASTRTPS_DEFAULT_PROFILES_FILE``,
  what Fast DDS 2.14 reads, or ``FASTDDS_DEFAULT_PROFILES_FILE``, its 3.x name) or asks for
  a wider range, the project's profile (:data:`LOOPBACK_PROFILE`) is used: UDPv4 on
  127.0.0.1 only (no shared memory), discovery by unicast to 127.0.0.1, and the range
  ``SYSTEM_DEFAULT`` so that rmw applies the profile as it is (with LOCALHOST it would add
  its own transport again). Peers with rmw's LOCALHOST discover these nodes as before.
"""
from __future__ import annotations

import os
from pathlib import Path
from typing import Mapping, MutableMapping

DISCOVERY_RANGE = "ROS_AUTOMATIC_DISCOVERY_RANGE"
DEFAULTS = {
    DISCOVERY_RANGE: "LOCALHOST",
    "RMW_IMPLEMENTATION": "rmw_fastrtps_cpp",
}


PROFILE_VARIABLES = ("FASTRTPS_DEFAULT_PROFILES_FILE", "FASTDDS_DEFAULT_PROFILES_FILE")
PROFILE_NAME = "fastdds_loopback.xml"


def loopback_profile() -> str:
    """Path of the project's Fast DDS profile: installed (share/moto_brake_ros/config) or,
    running from the source tree, beside this package."""
    try:
        from ament_index_python.packages import get_package_share_directory

        path = Path(get_package_share_directory("moto_brake_ros")) / "config" / PROFILE_NAME
        if path.is_file():
            return str(path)
    except (ImportError, LookupError, ValueError):
        pass
    return str(Path(__file__).resolve().parents[1] / "config" / PROFILE_NAME)


def prepare(environ: MutableMapping[str, str] | None = None) -> MutableMapping[str, str]:
    """Fill in the defaults the user has not set (in place; ``os.environ`` by default)."""
    env = os.environ if environ is None else environ
    if not any(env.get(v) for v in PROFILE_VARIABLES) and \
            env.get(DISCOVERY_RANGE, "LOCALHOST") in ("", "LOCALHOST") and \
            env.get("RMW_IMPLEMENTATION", "rmw_fastrtps_cpp") in ("", "rmw_fastrtps_cpp"):
        profile = loopback_profile()
        for variable in PROFILE_VARIABLES:
            env[variable] = profile
        env[DISCOVERY_RANGE] = "SYSTEM_DEFAULT"  # the profile is the localhost range
    for key, value in DEFAULTS.items():
        if not env.get(key):
            env[key] = value
    return env


def child_environment(extra: Mapping[str, str] | None = None,
                      base: Mapping[str, str] | None = None) -> dict[str, str]:
    """Environment for a child ROS process: ``base`` (default: ours) + ``extra`` + defaults."""
    env = dict(os.environ if base is None else base)
    env.update(extra or {})
    prepare(env)
    return env
