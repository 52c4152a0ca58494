"""rosbag2 bags in MCAP format with the rosbags library: types from the workspace's .msg files.

Messages are written as the CDR bytes rclpy serialises (no re-encoding), with their full
message definitions, so ``ros2 bag info/play``, Foxglove and the ``mcap`` tools open the
bag. A bag is whole once its writer is closed (the recorder closes it on shutdown, SIGINT and SIGTERM included):
rosbags writes ``metadata.yaml`` and the MCAP file's chunks and summary then, so the bag of a process killed
outright is unreadable, and :func:`read_messages` says so (``test/test_bag.py``).
"""

from __future__ import annotations

from pathlib import Path

from ament_index_python.packages import get_package_share_directory
from rosbags.rosbag2 import Reader, ReaderError, StoragePlugin, Writer
from rosbags.typesys import Stores, get_types_from_msg, get_typestore
from rosbags.typesys.store import Typestore

MSG_PACKAGE = "rampgame_msgs"


def workspace_typestore() -> Typestore:
    """ROS 2 Jazzy's standard types plus every rampgame_msgs type, read from the installed .msg files."""
    store = get_typestore(Stores.ROS2_JAZZY)
    msg_dir = Path(get_package_share_directory(MSG_PACKAGE)) / "msg"
    types = {}
    for msg_file in sorted(msg_dir.glob("*.msg")):
        types.update(get_types_from_msg(msg_file.read_text(), f"{MSG_PACKAGE}/msg/{msg_file.stem}"))
    store.register(types)
    return store


class BagWriter:
    """Writes serialised messages topic by topic into an MCAP rosbag2."""

    def __init__(self, path: Path) -> None:
        path = Path(path)
        if path.exists():
            raise ValueError(f"bag path {path} exists already")
        if not path.parent.is_dir():
            raise ValueError(f"bag folder {path.parent} does not exist")
        self.store = workspace_typestore()
        self._writer = Writer(path, version=9, storage_plugin=StoragePlugin.MCAP)
        self._writer.open()
        self._connections = {}

    def write(self, topic: str, msgtype: str, timestamp_ns: int, data: bytes) -> None:
        """Append one CDR-serialised message (``msgtype`` like ``rampgame_msgs/msg/StepInfo``)."""
        connection = self._connections.get(topic)
        if connection is None:
            connection = self._connections[topic] = self._writer.add_connection(topic, msgtype, typestore=self.store)
        self._writer.write(connection, timestamp_ns, data)

    def close(self) -> None:
        """Finish the bag (index and metadata)."""
        self._writer.close()


def read_messages(path: Path, topics: list[str]):
    """Yield (topic, timestamp, deserialised message) of ``topics`` from a bag."""
    store = workspace_typestore()
    try:
        reader = Reader(path)
        reader.open()
    except FileNotFoundError as error:
        raise ValueError(f"{path} is not a readable rosbag2 folder: no metadata.yaml (a recording whose writer was "
                         "never closed, its process killed, or not a bag at all)") from error
    except (ReaderError, KeyError, TypeError, ValueError) as error:  # rosbags' reading of a malformed metadata.yaml
        raise ValueError(f"{path} is not a readable rosbag2 folder: {error or type(error).__name__}") from error
    try:
        connections = [c for c in reader.connections if c.topic in topics]
        if not connections:  # rosbags reads every connection when given none
            return
        for connection, timestamp, raw in reader.messages(connections=connections):
            yield connection.topic, timestamp, store.deserialize_cdr(raw, connection.msgtype)
    finally:
        reader.close()
