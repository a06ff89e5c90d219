"""What a bag says its JointState topic is, judged before its messages are decoded.

robodyn decodes sensor_msgs/msg/JointState with typestores of its own choosing
(`runs.joint_state_codec`), by the type's name. A bag also carries how its messages are
encoded and, mostly, their definition:

- MCAP files from other writers (Foxglove's, foxglove_bridge) mix ROS 2 channels with
  channels of other schema encodings (jsonschema, protobuf, flatbuffer). rosbags' MCAP
  reader fails the whole file on such a schema with a bare KeyError ('jsonschema');
  `any_schema_encoding` lets it read them as definitions it does not know, and
  `check_topic` refuses only a chosen topic whose messages are not CDR.
"""

from __future__ import annotations

import contextlib
from collections.abc import Iterator, Sequence
from typing import TYPE_CHECKING, Any

from robodyn.errors import InputError, one_line

if TYPE_CHECKING:
    from rosbags.interfaces import Connection

ROS_SCHEMA_ENCODINGS = ("ros2msg", "ros2idl", "omgidl", "")  # what rosbags' MCAP reader parses


@contextlib.contextmanager
def any_schema_encoding() -> Iterator[None]:
    """rosbags' MCAP reader taking a schema of any encoding as a definition it does not
    know (its own map knows only ROS's and fails the file otherwise); restored after."""
    import rosbags.rosbag2.storage_mcap as mcap
    from rosbags.interfaces import MessageDefinition, MessageDefinitionFormat

    saved = mcap.get_msgdef

    def get_msgdef(schema: Any) -> MessageDefinition:
        if schema is not None and schema.encoding not in ROS_SCHEMA_ENCODINGS:
            return MessageDefinition(MessageDefinitionFormat.NONE, "")
        return saved(schema)

    mcap.get_msgdef = get_msgdef
    try:
        yield
    finally:
        mcap.get_msgdef = saved


def check_topic(path: str, topic: str, connections: Sequence[Connection], ros1: bool) -> None:
    """Refuse a JointState topic whose messages are not CDR (ROS 2).

    Raises:
        InputError: naming the bag, the topic and the encoding.
    """
    for connection in connections:
        where = f"{path}: topic {topic}"
        encoding = getattr(connection.ext, "serialization_format", "cdr")
        if not ros1 and encoding != "cdr":
            raise InputError(f"{where} holds {one_line(repr(encoding))}-encoded messages; "
                             "robodyn decodes JointState in CDR, as ROS 2 records it",
                             "record the topic with ros2 bag record (or convert it to CDR)")
