"""``metadata.yaml`` of a rosbag2 bag (version 9), for bags of one or more MCAP files.

rosbags' Writer writes this file for a single-file bag; the split writer and
``bag reindex`` need it for several files, so it is built here in the same layout
(what ``ros2 bag info`` / rosbags' Reader expect).
"""
from __future__ import annotations

import os
from dataclasses import dataclass, field
from io import StringIO
from pathlib import Path

VERSION = 9
DISTRO = "jazzy"


@dataclass
class FileStats:
    """One storage file: name relative to the bag, time range and message count."""
    path: str
    start_ns: int = 2**63 - 1
    end_ns: int = 0
    count: int = 0
    per_connection: dict[int, int] = field(default_factory=dict)

    def add(self, timestamp: int, connection_id: int = 0) -> None:
        self.start_ns = min(self.start_ns, timestamp)
        self.end_ns = max(self.end_ns, timestamp)
        self.count += 1
        self.per_connection[connection_id] = self.per_connection.get(connection_id, 0) + 1


@dataclass
class TopicStats:
    """One connection (topic + type) of the bag with its total message count."""
    name: str
    msgtype: str
    digest: str
    offered_qos_profiles: list = field(default_factory=list)  # rosbags Qos tuples
    serialization_format: str = "cdr"
    count: int = 0


def build(files: list[FileStats], topics: list[TopicStats],
          custom_data: dict[str, str] | None = None) -> dict:
    """The ``rosbag2_bagfile_information`` document for ``files`` and ``topics``."""
    from rosbags.rosbag2.metadata import dump_qos_v9

    used = [f for f in files if f.count] or files[:1]
    start = min((f.start_ns for f in used if f.count), default=0)
    end = max((f.end_ns for f in used if f.count), default=0)
    return {"rosbag2_bagfile_information": {
        "version": VERSION,
        "storage_identifier": "mcap",
        "relative_file_paths": [f.path for f in files],
        "duration": {"nanoseconds": max(0, end - start)},
        "starting_time": {"nanoseconds_since_epoch": start},
        "message_count": sum(t.count for t in topics),
        "topics_with_message_count": [
            {"topic_metadata": {
                "name": t.name,
                "type": t.msgtype,
                "serialization_format": t.serialization_format,
                "offered_qos_profiles": dump_qos_v9(list(t.offered_qos_profiles)),
                "type_description_hash": t.digest,
            }, "message_count": t.count}
            for t in topics],
        "compression_format": "",
        "compression_mode": "",
        "files": [
            {"path": f.path,
             "starting_time": {"nanoseconds_since_epoch": f.start_ns if f.count else start},
             "duration": {"nanoseconds": max(0, f.end_ns - f.start_ns) if f.count else 0},
             "message_count": f.count}
            for f in files],
        "custom_data": dict(custom_data) if custom_data else None,
        "ros_distro": DISTRO,
    }}


def dump(document: dict) -> str:
    from ruamel.yaml import YAML

    yaml = YAML(typ="safe")
    yaml.default_flow_style = False
    yaml.width = 4096  # keep the long RIHS01 hashes on one line
    stream = StringIO()
    yaml.dump(document, stream)
    return stream.getvalue()


def write(bag_dir: Path, document: dict) -> None:
    """Replace ``bag_dir/metadata.yaml`` atomically (a reader never sees half a file)."""
    path = Path(bag_dir) / "metadata.yaml"
    tmp = path.with_suffix(".yaml.tmp")
    tmp.write_text(dump(document), "utf8")
    os.replace(tmp, path)
