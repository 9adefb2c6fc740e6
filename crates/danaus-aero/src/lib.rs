//! `danaus-aero`: under construction.
