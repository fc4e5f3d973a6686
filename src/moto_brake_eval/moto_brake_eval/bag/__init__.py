"""rosbag2 bags of moto-brake: writing (split MCAP files), reading, re-indexing, summaries.

No rclpy here (the recorder/player nodes are the ROS adapters), so evaluation code and
tests can read bags without a ROS graph:

- :mod:`.typesys`: the rosbags typestore (Jazzy + ``moto_brake_msgs`` from the ament index);
- :mod:`.writer`: :class:`~.writer.SplitBagWriter`, rosbags' rosbag2 writer split into
  small MCAP files so that a killed recorder loses little;
- :mod:`.reader`: :func:`~.reader.read_messages`, :func:`~.reader.bag_info`,
  :class:`~.errors.BagError`;
- :mod:`.reindex`: rebuild ``metadata.yaml`` (and truncated files) of a killed recording;
- :mod:`.info`: the text of ``moto-brake info``.
"""
from .errors import BagError

__all__ = ["BagError"]
