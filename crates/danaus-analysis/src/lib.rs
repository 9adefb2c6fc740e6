//! # danaus-analysis
pub mod error;
pub mod floquet;
pub mod shooting;
pub mod abdomen;
