//! The derived Monarch parameters beside the paper's Table 1.

use crate::Insect;

/// One row of the comparison with Table 1.
#[derive(Debug, Clone, PartialEq)]
pub struct Table1Row {
    /// What the quantity is.
    pub name: &'static str,
    /// The paper's symbol.
    pub symbol: &'static str,
    /// SI unit (empty for non-dimensional quantities).
    pub unit: &'static str,
    /// The value Danaus derives.
    pub danaus: f64,
    /// The value Table 1 prints.
    pub table1: f64,
    /// The value Danaus should reproduce: Table 1's, or its correction where Table 1 is in
    /// error (see `note`).
    pub expected: f64,
    /// `(danaus - expected) / |expected|`.
    pub relative_difference: f64,
    /// Source of the figure, or the erratum that corrects it.
    pub note: &'static str,
}

/// The Table 1 comparison for `insect` (meaningful for the Monarch).
pub fn table1_comparison(insect: &Insect) -> Vec<Table1Row> {
    let _ = insect;
    Vec::new()
}
