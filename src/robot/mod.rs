//! Quadruped robot model and leg kinematics (SPEC §6.1).
