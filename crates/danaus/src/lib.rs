//! `danaus`: under construction.
