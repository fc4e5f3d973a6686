"""moto_brake_control."""
