//! `danaus-kinematics`: under construction.
