"""``readers_to_match``: the readers the graph shows that a writer has not matched yet; a
reader that can never match a VOLATILE writer (it asks TRANSIENT_LOCAL) does not count."""
from rclpy.node import Node
from std_msgs.msg import Float64

from moto_brake_ros.intra import CountedPublisher, IntraProcess, make_publisher, readers_to_match
from moto_brake_ros.qos import control_qos, controller_output_qos
from moto_brake_ros.testing import spin_until


def test_matched_readers_leave_nothing_to_wait_for_a_latched_one_is_not_waited_for(rclpy_context,
                                                                                  executor):
    writer_node = Node("writer", context=rclpy_context)
    reader_node = Node("reader", context=rclpy_context)
    for node in (writer_node, reader_node):
        executor.add_node(node)
    plain = CountedPublisher(writer_node, Float64, "/plain", control_qos())
    local = make_publisher(writer_node, IntraProcess(), Float64, "/local", control_qos())
    assert readers_to_match(writer_node, plain) == 0   # nobody there: nothing to wait for
    for topic in ("/plain", "/local"):
        reader_node.create_subscription(Float64, topic, lambda _m: None, control_qos())
    # a TRANSIENT_LOCAL reader never matches these VOLATILE writers: not waited for
    reader_node.create_subscription(Float64, "/plain", lambda _m: None,
                                    controller_output_qos())
    spin_until(executor, lambda: len(writer_node.get_subscriptions_info_by_topic("/plain"))
               == 2, 30, "both readers in the writer's graph")
    spin_until(executor, lambda: readers_to_match(writer_node, plain) == 0
               and readers_to_match(writer_node, local) == 0, 30, "the matches")
    assert (plain.dds_readers, local.dds_readers) == (1, 1)
