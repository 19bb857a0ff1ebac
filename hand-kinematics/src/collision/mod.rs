//! Collision checks with parry3d-f64: self-collision, objects, trajectories.
