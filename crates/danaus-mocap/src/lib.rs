//! `danaus-mocap`: under construction.
