//! actuator service: executes plans on the (simulated) gripper
