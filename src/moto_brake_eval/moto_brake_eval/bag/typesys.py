"""Message definitions for writing bags: rosbags' Jazzy typestore plus our own messages.

rosbags ships the definitions of the standard Jazzy interfaces (std_msgs, rosgraph_msgs,
...), not ours. Ours are registered from the ``.msg`` files that the ``moto_brake_msgs``
build installs (``share/moto_brake_msgs/msg/*.msg``, found through the ament index), so the
bag always carries the definitions that the running nodes were built from. Any other
type missing from the store is looked up the same way (``share/<pkg>/msg/<Type>.msg``),
so a topic of a third-party package that is installed can still be recorded.

Reading never uses this module: readers decode with the definitions stored in the bag.
"""
from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Iterator

if TYPE_CHECKING:
    from rosbags.typesys.store import Typestore

OUR_PACKAGE = "moto_brake_msgs"


def _package_share(package: str) -> Path | None:
    from ament_index_python.packages import PackageNotFoundError, get_package_share_directory

    try:
        return Path(get_package_share_directory(package))
    except (PackageNotFoundError, ValueError, LookupError):
        return None


def msg_file(msgtype: str) -> Path | None:
    """The installed ``.msg`` file of ``pkg/msg/Type`` (ament index), or None."""
    parts = msgtype.split("/")
    if len(parts) != 3 or parts[1] != "msg":
        return None
    share = _package_share(parts[0])
    if share is None:
        return None
    path = share / "msg" / f"{parts[2]}.msg"
    return path if path.is_file() else None


def _nested_names(desc) -> Iterator[str]:
    """Type names referenced by a rosbags field description (nested tuples of nodes)."""
    if isinstance(desc, str):
        if "/" in desc:
            yield desc
    elif isinstance(desc, (tuple, list)):
        for item in desc:
            yield from _nested_names(item)


def ensure_type(typestore: "Typestore", msgtype: str) -> bool:
    """Make ``msgtype`` and everything it references known to ``typestore``.

    Returns False when some definition cannot be found (neither in rosbags' store nor
    installed); the store then stays as it was for the missing names.
    """
    from rosbags.typesys import get_types_from_msg

    pending, seen = [msgtype], set()
    while pending:
        name = pending.pop()
        if name in seen:
            continue
        seen.add(name)
        if name not in typestore.fielddefs:
            path = msg_file(name)
            if path is None:
                return False
            typestore.register(get_types_from_msg(path.read_text(), name))
        _consts, fields = typestore.fielddefs[name]
        for _field, desc in fields:
            pending.extend(_nested_names(desc))
    return True


def build_typestore() -> "Typestore":
    """rosbags' Jazzy typestore with every installed ``moto_brake_msgs`` message added."""
    from rosbags.typesys import Stores, get_types_from_msg, get_typestore

    typestore = get_typestore(Stores.ROS2_JAZZY)
    share = _package_share(OUR_PACKAGE)
    if share is not None:
        types = {}
        for path in sorted((share / "msg").glob("*.msg")):
            types.update(get_types_from_msg(path.read_text(), f"{OUR_PACKAGE}/msg/{path.stem}"))
        typestore.register(types)
    return typestore


def message_class(msgtype: str):
    """The generated Python class of ``pkg/msg/Type`` (for rclpy endpoints), or None.

    Raw publishers/subscriptions still need the class: rclpy takes the type support from
    it. Imported by name, as ``ros2 topic`` does, so any installed package works.
    """
    import importlib

    parts = msgtype.split("/")
    if len(parts) != 3:
        return None
    try:
        module = importlib.import_module(f"{parts[0]}.{parts[1]}")
    except ImportError:
        return None
    return getattr(module, parts[2], None)
