"""Names of the rider's topics, for the simulator, the controllers and the recorder."""
from __future__ import annotations

# the scenario's rider demand, spans of samples (RiderDemand; the simulator publishes it)
RIDER_PROFILE = "rider_profile"
# an external rider's demand, the latest value (std_msgs/Float64; a user's node, teleop)
RIDER_DEMAND = "rider_demand"


def per_wheel(name: str, wheel: str) -> str:
    """``name/<wheel>``, relative to the namespace."""
    return f"{name}/{wheel}"
