//! Trot and steering gait, swing and support trajectories, path → gait plan (SPEC §6.2–6.5).
