"""The MCAP bags: what a closed bag holds reads back, a bag whose writer was never closed is a clear error."""

from __future__ import annotations

import pytest
from rosbags.typesys.stores.ros2_jazzy import std_msgs__msg__String as String

from rampgame_observers.bag import BagWriter, read_messages

STRING = "std_msgs/msg/String"


def _write(writer: BagWriter, count: int) -> None:
    for i in range(count):
        writer.write("/chat", STRING, 1000 * i, writer.store.serialize_cdr(String(data=f"message {i}"), STRING))


def test_a_closed_bag_reads_back_in_order(tmp_path):
    writer = BagWriter(tmp_path / "bag")
    _write(writer, 300)
    writer.close()
    read = list(read_messages(tmp_path / "bag", ["/chat"]))
    assert [m.data for _, _, m in read] == [f"message {i}" for i in range(300)]
    assert [t for _, t, _ in read] == [1000 * i for i in range(300)]
    assert list(read_messages(tmp_path / "bag", ["/other"])) == []


def test_a_bag_whose_writer_was_never_closed_is_a_clear_error(tmp_path):
    writer = BagWriter(tmp_path / "bag")  # as left by a process killed outright: no metadata.yaml, no summary
    _write(writer, 300)
    with pytest.raises(ValueError, match="no metadata.yaml .*never closed"):
        list(read_messages(tmp_path / "bag", ["/chat"]))
    writer.close()


def test_a_bag_path_that_exists_or_has_no_folder_is_refused(tmp_path):
    (tmp_path / "taken").mkdir()
    with pytest.raises(ValueError, match="exists already"):
        BagWriter(tmp_path / "taken")
    with pytest.raises(ValueError, match="does not exist"):
        BagWriter(tmp_path / "missing" / "bag")
