"""Reading rosbag2 bags for evaluation code, the player and ``moto-brake info``.

Decoding uses only the message definitions stored in the bag (rosbags' AnyReader builds
its typestore from them), so a bag stays readable after our ``.msg`` files change and a
bag of another program needs nothing installed. Every failure the user can cause (a
path that is no bag, a missing ``metadata.yaml``, a truncated file, types without
definitions) becomes a :class:`BagError` with a one-line message that says what to do.

Public API::

    read_messages(bag, topics=None, start_ns=None)
        -> Iterator[BagMessage(topic, msgtype, timestamp_ns, message)]
    read_raw(bag, topics=None, start_ns=None)
        -> Iterator[RawMessage(topic, msgtype, timestamp_ns, data, qos)]
    bag_info(bag)                   -> BagInfo (files, times, per-topic counts; no decoding)
"""
from __future__ import annotations

from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Iterable, Iterator, NamedTuple

from .errors import BagError

__all__ = ["BagError", "BagMessage", "RawMessage", "TopicInfo", "BagInfo",
           "read_messages", "read_raw", "bag_info", "topic_qos"]

MCAP_MAGIC = b"\x89MCAP0\r\n"
_STORAGE = {".mcap": "mcap", ".db3": "sqlite3"}


class BagMessage(NamedTuple):
    """One decoded message: ``message`` is a rosbags dataclass with the ROS field names."""
    topic: str
    msgtype: str
    timestamp_ns: int  # the bag's receive time stamp
    message: Any


class RawMessage(NamedTuple):
    """One message as stored: CDR bytes, plus the QoS profiles offered when recorded."""
    topic: str
    msgtype: str
    timestamp_ns: int
    data: bytes
    qos: tuple  # rosbags Qos tuples, possibly empty


@dataclass(frozen=True)
class TopicInfo:
    name: str
    msgtype: str
    count: int
    serialization_format: str
    has_definition: bool


@dataclass(frozen=True)
class BagInfo:
    path: Path
    storage: str
    files: tuple[Path, ...]
    size_bytes: int
    start_ns: int
    end_ns: int
    message_count: int
    topics: tuple[TopicInfo, ...]

    @property
    def duration_ns(self) -> int:
        return max(0, self.end_ns - self.start_ns)


def _reindex_hint(path: Path) -> str:
    return f"run `moto-brake bag reindex {path}` to recover what it holds"


def _check_layout(path: Path) -> None:
    """Catch what rosbags reports obscurely (or not at all) with a message naming the file."""
    if not path.exists():
        raise BagError(f"{path}: no such file or directory")
    if path.is_file():
        if path.suffix != ".mcap":
            raise BagError(f"{path}: not a bag (a rosbag2 bag is a directory with "
                           "metadata.yaml, or a single .mcap file)")
        _check_mcap_file(path, path)
        return
    meta = path / "metadata.yaml"
    storage_files = sorted(path.glob("*.mcap")) + sorted(path.glob("*.db3"))
    if not meta.is_file():
        if storage_files:
            raise BagError(f"{path}: no metadata.yaml (was the recorder killed?); "
                           + _reindex_hint(path))
        raise BagError(f"{path}: not a bag (no metadata.yaml and no .mcap/.db3 files)")
    for file in listed_files(path):
        if not file.exists():
            raise BagError(f"{path}: metadata.yaml lists {file.name}, which is missing; "
                           + _reindex_hint(path))
        if file.suffix == ".mcap":
            _check_mcap_file(file, path)


def listed_files(bag: Path) -> list[Path]:
    """Storage files that ``bag/metadata.yaml`` lists (BagError if it is unreadable)."""
    from ruamel.yaml import YAML, YAMLError

    meta = Path(bag) / "metadata.yaml"
    try:
        doc = YAML(typ="safe").load(meta.read_text())
        names = doc["rosbag2_bagfile_information"]["relative_file_paths"]
        return [Path(bag) / Path(str(name)).name for name in names]
    except (OSError, YAMLError, KeyError, TypeError) as exc:
        raise BagError(f"{meta}: not rosbag2 metadata ({_one_line(exc)})") from None


def _check_mcap_file(file: Path, bag: Path) -> None:
    size = file.stat().st_size
    with open(file, "rb") as stream:
        head = stream.read(8)
        stream.seek(max(0, size - 8))
        tail = stream.read(8)
    if head != MCAP_MAGIC:
        raise BagError(f"{file}: not an MCAP file (bad magic)")
    if size < 16 or tail != MCAP_MAGIC:
        raise BagError(f"{file}: truncated MCAP file (no footer; was the recorder "
                       f"killed?); " + _reindex_hint(bag))


def _one_line(exc: BaseException) -> str:
    if isinstance(exc, KeyError):
        return f"missing key {exc}"
    text = " ".join(str(exc).split())
    return text if len(text) < 300 else text[:297] + "..."


@contextmanager
def _any_reader(bag: Path | str):
    """rosbags' AnyReader on ``bag``, opened, with errors turned into BagError."""
    from rosbags.highlevel import AnyReader, AnyReaderError

    path = Path(bag)
    _check_layout(path)
    from rosbags.typesys import Stores, get_typestore

    try:
        # Only the bag's own definitions: the fallback store (used by rosbags when the bag
        # has none at all) is empty, so such a bag still opens for info and raw playback.
        reader = AnyReader([path], default_typestore=get_typestore(Stores.EMPTY))
        reader.open()
    except (AnyReaderError, OSError, KeyError, ValueError) as exc:
        raise BagError(f"{path}: cannot open ({_one_line(exc)})") from None
    try:
        yield reader
    except (AnyReaderError, OSError, KeyError) as exc:
        raise BagError(f"{path}: read failed ({_one_line(exc)}); " + _reindex_hint(path)) \
            from None
    finally:
        reader.close()


def _select(reader, topics: Iterable[str] | None, bag: Path, need_definitions: bool):
    conns = list(reader.connections)
    if topics is not None:
        wanted = set(topics)
        conns = [c for c in conns if c.topic in wanted]
        missing = wanted - {c.topic for c in conns}
        if missing:
            raise BagError(f"{bag}: no topic(s) {', '.join(sorted(missing))} in the bag "
                           f"(it has {', '.join(sorted({c.topic for c in reader.connections}))})")
    if need_definitions:
        unknown = sorted({f"{c.topic} ({c.msgtype})" for c in conns
                          if c.msgtype not in reader.typestore.fielddefs})
        if unknown:
            raise BagError(f"{bag}: no message definitions stored for {', '.join(unknown)}; "
                           "cannot decode (pass topics=... to read the others)")
    return conns


def read_messages(bag: Path | str, topics: Iterable[str] | None = None,
                  start_ns: int | None = None) -> Iterator[BagMessage]:
    """Decoded messages of ``topics`` (default: all) in time-stamp order, from ``start_ns``."""
    from rosbags.highlevel import AnyReaderError

    with _any_reader(bag) as reader:
        conns = _select(reader, topics, Path(bag), need_definitions=True)
        if not conns:
            return  # rosbags would read *every* connection for an empty list
        for conn, timestamp, raw in reader.messages(connections=conns, start=start_ns):
            try:
                message = reader.deserialize(raw, conn.msgtype)
            except AnyReaderError as exc:
                raise BagError(f"{bag}: a {conn.msgtype} message on {conn.topic} does not "
                               f"decode ({_one_line(exc)})") from None
            yield BagMessage(conn.topic, conn.msgtype, timestamp, message)


def read_raw(bag: Path | str, topics: Iterable[str] | None = None,
             start_ns: int | None = None) -> Iterator[RawMessage]:
    """Messages of ``topics`` (default: all) as stored (CDR bytes), time-stamp order."""
    with _any_reader(bag) as reader:
        conns = _select(reader, topics, Path(bag), need_definitions=False)
        if not conns:
            return
        for conn, timestamp, raw in reader.messages(connections=conns, start=start_ns):
            yield RawMessage(conn.topic, conn.msgtype, timestamp, bytes(raw),
                             tuple(getattr(conn.ext, "offered_qos_profiles", ()) or ()))


def topic_qos(bag: Path | str) -> dict[str, tuple]:
    """Recorded offered QoS profiles (rosbags Qos tuples) per topic."""
    with _any_reader(bag) as reader:
        return {c.topic: tuple(getattr(c.ext, "offered_qos_profiles", ()) or ())
                for c in reader.connections}


def bag_info(bag: Path | str) -> BagInfo:
    """Summary of ``bag`` from its index/metadata (nothing is decoded)."""
    path = Path(bag)
    with _any_reader(path) as reader:
        files = tuple(listed_files(path)) if path.is_dir() else (path,)
        counts: dict[tuple[str, str], int] = {}
        formats: dict[tuple[str, str], str] = {}
        for conn in reader.connections:
            key = (conn.topic, conn.msgtype)
            counts[key] = counts.get(key, 0) + conn.msgcount
            formats[key] = getattr(conn.ext, "serialization_format", "cdr")
        topics = tuple(TopicInfo(t, m, n, formats[(t, m)], m in reader.typestore.fielddefs)
                       for (t, m), n in sorted(counts.items()))
        storage = ",".join(sorted({_STORAGE.get(p.suffix, p.suffix) for p in files}))
        return BagInfo(path=path, storage=storage, files=files,
                       size_bytes=sum(p.stat().st_size for p in files),
                       start_ns=reader.start_time if reader.message_count else 0,
                       # rosbags' end_time is "after the latest message": latest + 1 ns
                       end_ns=reader.end_time - 1 if reader.message_count else 0,
                       message_count=reader.message_count, topics=topics)
