"""Universal Robots arms over RTDE (ur-rtde)."""
