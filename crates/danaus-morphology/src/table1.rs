//! The derived parameters of an insect beside the paper's Table 1 (the Monarch), for the
//! `danaus morphology` report and for the tests.

use crate::{Insect, WingMassCentre};

/// One row of the comparison with Table 1.
#[derive(Debug, Clone, PartialEq)]
pub struct Table1Row {
    /// What the quantity is.
    pub name: &'static str,
    /// The paper's symbol.
    pub symbol: &'static str,
    /// SI unit (empty for non-dimensional quantities).
    pub unit: &'static str,
    /// The value Danaus derives (`None` where the paper does not define the quantity).
    pub danaus: Option<f64>,
    /// The value Table 1 prints (`None` for rows Table 1 lacks).
    pub table1: Option<f64>,
    /// The value Danaus should reproduce: Table 1's, or its correction where Table 1 is in
    /// error (see `note`). `None` if there is nothing to compare with.
    pub expected: Option<f64>,
    /// `(danaus - expected) / |expected|`, when both exist.
    pub relative_difference: Option<f64>,
    /// Where the value comes from, or the erratum that corrects Table 1.
    pub note: &'static str,
}

fn row(
    name: &'static str,
    symbol: &'static str,
    unit: &'static str,
    danaus: Option<f64>,
    table1: Option<f64>,
    expected: Option<f64>,
    note: &'static str,
) -> Table1Row {
    let relative_difference = match (danaus, expected) {
        (Some(d), Some(e)) => Some((d - e) / e.abs()),
        _ => None,
    };
    Table1Row {
        name,
        symbol,
        unit,
        danaus,
        table1,
        expected,
        relative_difference,
        note,
    }
}

/// Table 1's figures, as printed.
mod printed {
    pub const M_B: f64 = 1.485e-4;
    pub const H_B: f64 = 1.463e-2;
    pub const W_B: f64 = 5.680e-3;
    pub const J_BXX: f64 = 5.9887e-10;
    pub const J_BYY: f64 = 2.9481e-9;
    pub const J_BZZ: f64 = 2.9481e-9;
    pub const M_A: f64 = 1.092e-4;
    pub const H_A: f64 = 1.738e-2;
    pub const W_A: f64 = 3.710e-3;
    pub const J_AXX: f64 = 1.8788e-10;
    pub const J_AYY: f64 = 1.1089e-8;
    pub const J_AZZ: f64 = 1.1089e-8;
    pub const M_R: f64 = 2.5100e-5;
    pub const C_BAR: f64 = 2.0905e-2;
    pub const L: f64 = 6.0996e-2;
    pub const J_RXX: f64 = 2.7568e-8;
    pub const J_RXY: f64 = 2.4957e-9;
    pub const J_RYY: f64 = 2.5799e-9;
    pub const J_RZZ: f64 = 3.0148e-8;
    pub const NU_RX: f64 = -4.4378e-3;
    pub const NU_RY: f64 = 1.5176e-2;
    pub const S: f64 = 1.2751e-3;
    pub const AR: f64 = 2.9178;
    pub const R1: f64 = 4.9761e-1;
    pub const R2: f64 = 5.4332e-1;
    pub const R3: f64 = 5.8030e-1;
    pub const R_CP: f64 = 6.5148e-2;
    pub const V: f64 = 1.2496;
    pub const R1_V: f64 = 4.8750e-1;
    pub const R2_V: f64 = 5.1653e-1;
    pub const R_TOT: f64 = 3.3383e-2;
}

/// The insect's derived parameters beside the paper's Table 1 (meaningful for
/// [`Insect::monarch`]), row by row in Table 1's order, with one extra row for the
/// corrected centre of pressure S_3/S_2.
///
/// Errata (reference facts): `nu_Ry` is expected to be `r~_1 l` (erratum 7, Table 1
/// prints half of it); `r_cp` as printed is `l r~_3 / r~_2` and is reproduced as such,
/// beside the true centre of pressure `S_3 / S_2 = l r~_3^3 / r~_2^2` (erratum 1). Table 1's
/// `r_tot` is not defined anywhere in the paper and is not derived.
pub fn table1_comparison(insect: &Insect) -> Vec<Table1Row> {
    use printed::*;
    let w = insect.wing();
    let p = w.parameters();
    let m = insect.mass_model();
    let jb = m.thorax_inertia;
    let ja = m.abdomen.inertia;
    let jr = m.right_wing.inertia;
    let nu = m.right_wing.centre_of_mass;
    let given = "input (Table 1)";
    let s = Some;
    vec![
        row(
            "thorax mass",
            "m_B",
            "kg",
            s(m.thorax_mass),
            s(M_B),
            s(M_B),
            given,
        ),
        row(
            "thorax length",
            "h_B",
            "m",
            s(insect.thorax_length()),
            s(H_B),
            s(H_B),
            given,
        ),
        row(
            "thorax width",
            "w_B",
            "m",
            s(insect.thorax_width()),
            s(W_B),
            s(W_B),
            given,
        ),
        row(
            "thorax inertia",
            "J_Bxx",
            "kg m^2",
            s(jb[(0, 0)]),
            s(J_BXX),
            s(J_BXX),
            "cylinder, section V.A",
        ),
        row(
            "thorax inertia",
            "J_Byy",
            "kg m^2",
            s(jb[(1, 1)]),
            s(J_BYY),
            s(J_BYY),
            "cylinder, section V.A",
        ),
        row(
            "thorax inertia",
            "J_Bzz",
            "kg m^2",
            s(jb[(2, 2)]),
            s(J_BZZ),
            s(J_BZZ),
            "cylinder, section V.A",
        ),
        row(
            "abdomen mass",
            "m_A",
            "kg",
            s(m.abdomen.mass),
            s(M_A),
            s(M_A),
            given,
        ),
        row(
            "abdomen length",
            "h_A",
            "m",
            s(insect.abdomen_length()),
            s(H_A),
            s(H_A),
            given,
        ),
        row(
            "abdomen width",
            "w_A",
            "m",
            s(insect.abdomen_width()),
            s(W_A),
            s(W_A),
            given,
        ),
        row(
            "abdomen inertia",
            "J_Axx",
            "kg m^2",
            s(ja[(0, 0)]),
            s(J_AXX),
            s(J_AXX),
            "cylinder about the joint",
        ),
        row(
            "abdomen inertia",
            "J_Ayy",
            "kg m^2",
            s(ja[(1, 1)]),
            s(J_AYY),
            s(J_AYY),
            "cylinder about the joint",
        ),
        row(
            "abdomen inertia",
            "J_Azz",
            "kg m^2",
            s(ja[(2, 2)]),
            s(J_AZZ),
            s(J_AZZ),
            "erratum 3: w_A, not w_B (Table 1 agrees)",
        ),
        row(
            "wing mass",
            "m_R",
            "kg",
            s(m.right_wing.mass),
            s(M_R),
            s(M_R),
            given,
        ),
        row(
            "mean chord",
            "c_bar",
            "m",
            s(p.mean_chord),
            s(C_BAR),
            s(C_BAR),
            "S / l, eq. (12)",
        ),
        row(
            "span",
            "l",
            "m",
            s(p.span),
            s(L),
            s(L),
            "last chord-table sample",
        ),
        row(
            "wing inertia",
            "J_Rxx",
            "kg m^2",
            s(jr[(0, 0)]),
            s(J_RXX),
            s(J_RXX),
            "thin plate, section V.A",
        ),
        row(
            "wing inertia",
            "J_Rxy",
            "kg m^2",
            s(jr[(0, 1)]),
            s(J_RXY),
            s(J_RXY),
            "thin plate, section V.A",
        ),
        row(
            "wing inertia",
            "J_Ryy",
            "kg m^2",
            s(jr[(1, 1)]),
            s(J_RYY),
            s(J_RYY),
            "thin plate, section V.A",
        ),
        row(
            "wing inertia",
            "J_Rzz",
            "kg m^2",
            s(jr[(2, 2)]),
            s(J_RZZ),
            s(J_RZZ),
            "thin plate, section V.A",
        ),
        row(
            "wing mass centre",
            "nu_Rx",
            "m",
            s(nu.x),
            s(NU_RX),
            s(NU_RX),
            "thin plate, section V.A",
        ),
        row(
            "wing mass centre",
            "nu_Ry",
            "m",
            s(nu.y),
            s(NU_RY),
            if insect.wing_mass_centre() == WingMassCentre::Table1 {
                s(NU_RY)
            } else {
                s(R1 * L)
            },
            if insect.wing_mass_centre() == WingMassCentre::Table1 {
                "as run: Table 1's value, half of erratum 7's r1 l"
            } else {
                "erratum 7: = r1 l; Table 1 prints half"
            },
        ),
        row("wing area", "S", "m^2", s(p.area), s(S), s(S), "eq. (10)"),
        row(
            "aspect ratio",
            "AR",
            "",
            s(p.aspect_ratio),
            s(AR),
            s(AR),
            "eq. (11)",
        ),
        row(
            "radius of 1st moment",
            "r1",
            "",
            s(p.r[0]),
            s(R1),
            s(R1),
            "eq. (15)",
        ),
        row(
            "radius of 2nd moment",
            "r2",
            "",
            s(p.r[1]),
            s(R2),
            s(R2),
            "eq. (15)",
        ),
        row(
            "radius of 3rd moment",
            "r3",
            "",
            s(p.r[2]),
            s(R3),
            s(R3),
            "eq. (15)",
        ),
        row(
            "Table 1 r_cp",
            "l r3/r2",
            "m",
            s(p.paper_centre_of_pressure),
            s(R_CP),
            s(R_CP),
            "erratum 1: beyond the tip; not a centre of pressure",
        ),
        row(
            "centre of pressure",
            "S3/S2",
            "m",
            s(p.centre_of_pressure),
            None,
            s(L * R3 * R3 * R3 / (R2 * R2)),
            "erratum 1: l r3^3/r2^2 from Table 1's r2, r3",
        ),
        row(
            "virtual mass",
            "v",
            "",
            s(p.virtual_mass),
            s(V),
            s(V),
            "eq. (16)",
        ),
        row(
            "radius of 1st virtual-mass moment",
            "r1(v)",
            "",
            s(p.r_virtual[0]),
            s(R1_V),
            s(R1_V),
            "eq. (17)",
        ),
        row(
            "radius of 2nd virtual-mass moment",
            "r2(v)",
            "",
            s(p.r_virtual[1]),
            s(R2_V),
            s(R2_V),
            "eq. (17)",
        ),
        row(
            "r_tot",
            "r_tot",
            "m",
            None,
            s(R_TOT),
            None,
            "not defined in the paper; not derived",
        ),
    ]
}
