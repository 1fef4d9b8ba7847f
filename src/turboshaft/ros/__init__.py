"""ROS 2 adapters: the only part of turboshaft that imports rclpy.

Nothing in :mod:`turboshaft` imports this package; importing it does not import rclpy
either (the node modules do).
"""
