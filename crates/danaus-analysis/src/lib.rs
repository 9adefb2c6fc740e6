//! # danaus-analysis
