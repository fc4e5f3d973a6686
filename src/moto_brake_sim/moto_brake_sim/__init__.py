"""Straight-line motorcycle braking model (pure Python) and the simulator node.

Everything outside ``moto_brake_sim.nodes`` is free of ROS imports.
"""
