//! `danaus-morphology`: under construction.
