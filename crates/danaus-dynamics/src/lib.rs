//! `danaus-dynamics`: under construction.
