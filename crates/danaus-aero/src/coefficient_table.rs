//! A piecewise-polynomial interpolant of `C_L(alpha)` and `C_D(alpha)` on `[0, pi/2]`, for
//! the hot path of [`crate::QuasiSteadyModel::wing_load`].
//!
//! Every blade element needs `C_L` and `C_D` at its own angle of attack
//! `alpha = atan2(|U3|, |U1|)` (eqs. 19-22). For the smooth coefficient models
//! (Sane-Dickinson, Berman-Wang) that is an arctangent and two trigonometric calls per
//! element, about a third of a whole (62) right-hand side. The table works on the ratio
//! `rho = min(|U1|, |U3|) / max(|U1|, |U3|)` in `[0, 1]` instead: `alpha = atan(rho)` when
//! `|U3| <= |U1|` (the shallow branch) and `pi/2 - atan(rho)` otherwise (the steep branch).
//! `C(alpha(rho))` on each branch is analytic (the nearest singularities are those of
//! `atan` at `rho = +-i`), and the table holds it as one degree-7 polynomial per coefficient
//! on each of [`PIECES`] equal pieces of `[0, 1]`, interpolating at the 8 Chebyshev points
//! of the piece: one division and two short polynomials per element, no library call. For a
//! sinusoid `sin(k alpha + c)` the interpolation error is about `2 (k h / 2)^8 / 8!` with the
//! piece width `h = 1 / PIECES`: below `1e-16` for the Sane-Dickinson slopes (`k = 2.13`).
//! [`CoefficientTable::build`] measures the error against the exact model on a fine grid
//! and refuses (returns `None`) above [`TOLERANCE`], so a model the table does not represent
//! to round-off is evaluated exactly instead.

use std::f64::consts::{FRAC_PI_2, PI};

use crate::ForceCoefficients;

/// Pieces of `rho in [0, 1]` on each branch.
pub const PIECES: usize = 32;

/// Polynomial degree on each piece (8 Chebyshev interpolation points).
pub const DEGREE: usize = 7;

/// Largest accepted interpolation error, relative to `max(1, max |C|)` over `[0, pi/2]`.
pub const TOLERANCE: f64 = 1e-14;

const N: usize = DEGREE + 1;

/// `C_L`, `C_D` and the angle of attack itself as functions of the velocity ratio on the
/// shallow and the steep branch, degree-[`DEGREE`] polynomials on [`PIECES`] pieces, each
/// in the local variable `z in [-1, 1]` of its piece (monomial coefficients, evaluated by
/// Estrin's scheme). The angle `alpha(rho)` is `atan` of the ratio (analytic, its
/// singularities at `rho = +-i`): its interpolation error is about `2 (h / 4)^8`, below
/// `1e-16`, so the chordwise centre of pressure, which needs `alpha` itself, has it without
/// an `atan2` per element ([`CoefficientTable::eval_with_angle`]).
#[derive(Debug, Clone, PartialEq)]
pub struct CoefficientTable {
    /// Per branch (shallow, steep) and piece: 8 lift, 8 drag and 8 angle monomial
    /// coefficients.
    pieces: [Vec<[f64; 3 * N]>; 2],
    /// The measured largest error of either coefficient on the check grid.
    max_error: f64,
}

impl CoefficientTable {
    /// Interpolates `coefficients` piece by piece and checks the result on a grid of 64
    /// points per piece. `None` when the error exceeds [`TOLERANCE`] (a non-smooth model,
    /// such as a [`crate::Tabulated`] curve, or a very oscillatory one) or a value is not
    /// finite.
    pub fn build<C: ForceCoefficients + ?Sized>(coefficients: &C) -> Option<Self> {
        let width = 1.0 / PIECES as f64;
        let nodes: [f64; N] = std::array::from_fn(|k| (PI * (k as f64 + 0.5) / N as f64).cos());
        let monomial = chebyshev_to_monomial();
        let branch = |steep: bool| {
            let mut pieces = Vec::with_capacity(PIECES);
            for i in 0..PIECES {
                let a = i as f64 * width;
                let alpha = |z: f64| {
                    let t = (a + 0.5 * width * (z + 1.0)).atan();
                    if steep { FRAC_PI_2 - t } else { t }
                };
                let lift: [f64; N] = std::array::from_fn(|k| coefficients.lift(alpha(nodes[k])));
                let drag: [f64; N] = std::array::from_fn(|k| coefficients.drag(alpha(nodes[k])));
                let angle: [f64; N] = std::array::from_fn(|k| alpha(nodes[k]));
                let mut piece = [0.0; 3 * N];
                for (values, offset) in [(lift, 0), (drag, N), (angle, 2 * N)] {
                    // Chebyshev coefficients c_j = (2/N) sum_k f(x_k) T_j(x_k), c_0 halved.
                    let mut c = [0.0; N];
                    for (j, cj) in c.iter_mut().enumerate() {
                        let s: f64 = (0..N)
                            .map(|k| {
                                values[k] * (PI * j as f64 * (k as f64 + 0.5) / N as f64).cos()
                            })
                            .sum();
                        *cj = s * 2.0 / N as f64;
                    }
                    c[0] *= 0.5;
                    for (j, cj) in c.iter().enumerate() {
                        for (p, t) in monomial[j].iter().enumerate() {
                            piece[offset + p] += cj * t;
                        }
                    }
                }
                pieces.push(piece);
            }
            pieces
        };
        let mut table = Self {
            pieces: [branch(false), branch(true)],
            max_error: 0.0,
        };
        // Check on both branches at 64 points per piece, through the public evaluation.
        let samples = 64 * PIECES;
        let mut scale = 1.0f64;
        let mut error = 0.0f64;
        for s in 0..=samples {
            let rho = s as f64 / samples as f64;
            for (a1, a3) in [(1.0, rho), (rho, 1.0)] {
                let (cl, cd, a) = table.eval_with_angle(a1, a3);
                let alpha = f64::atan2(a3, a1);
                let (el, ed) = (coefficients.lift(alpha), coefficients.drag(alpha));
                if !(el.is_finite() && ed.is_finite() && cl.is_finite() && cd.is_finite()) {
                    return None;
                }
                scale = scale.max(el.abs()).max(ed.abs());
                error = error
                    .max((cl - el).abs())
                    .max((cd - ed).abs())
                    .max((a - alpha).abs());
            }
        }
        table.max_error = error;
        (error <= TOLERANCE * scale).then_some(table)
    }

    /// `(C_L, C_D)` at `alpha = atan2(a3, a1)` from `a1 = |e1.U| >= 0` and `a3 = |e3.U| >= 0`,
    /// not both zero (eqs. 19-22 without the arctangent).
    #[inline(always)]
    pub fn eval(&self, a1: f64, a3: f64) -> (f64, f64) {
        let (p, z) = self.piece(a1, a3);
        (estrin(&p[..N], z), estrin(&p[N..2 * N], z))
    }

    /// `(C_L, C_D, alpha)` at `alpha = atan2(a3, a1)`, as [`Self::eval`] with the angle of
    /// attack itself (eqs. 19-22) from the same piece, to round-off (checked by
    /// [`Self::build`] with the coefficients).
    #[inline(always)]
    pub fn eval_with_angle(&self, a1: f64, a3: f64) -> (f64, f64, f64) {
        let (p, z) = self.piece(a1, a3);
        (
            estrin(&p[..N], z),
            estrin(&p[N..2 * N], z),
            estrin(&p[2 * N..], z),
        )
    }

    /// The piece of `(a1, a3)` and the local variable `z` on it.
    #[inline(always)]
    fn piece(&self, a1: f64, a3: f64) -> (&[f64; 3 * N], f64) {
        let (steep, rho) = if a3 <= a1 { (0, a3 / a1) } else { (1, a1 / a3) };
        let t = (rho * PIECES as f64).clamp(0.0, PIECES as f64);
        let i = (t as usize).min(PIECES - 1);
        (&self.pieces[steep][i], 2.0 * (t - i as f64) - 1.0)
    }

    /// The largest error against the exact model measured by [`Self::build`].
    pub fn max_error(&self) -> f64 {
        self.max_error
    }
}

/// The degree-[`DEGREE`] polynomial with monomial coefficients `c` at `z`, by Estrin's
/// scheme.
#[inline(always)]
fn estrin(c: &[f64], z: f64) -> f64 {
    let z2 = z * z;
    let q0 = c[0] + c[1] * z + (c[2] + c[3] * z) * z2;
    let q1 = c[4] + c[5] * z + (c[6] + c[7] * z) * z2;
    q0 + q1 * (z2 * z2)
}

/// Monomial coefficients of the Chebyshev polynomials `T_0 .. T_DEGREE`
/// (`T_{j+1} = 2 z T_j - T_{j-1}`).
fn chebyshev_to_monomial() -> [[f64; N]; N] {
    let mut t = [[0.0; N]; N];
    t[0][0] = 1.0;
    t[1][1] = 1.0;
    for j in 1..N - 1 {
        for p in 0..N {
            let shifted = if p > 0 { 2.0 * t[j][p - 1] } else { 0.0 };
            t[j + 1][p] = shifted - t[j - 1][p];
        }
    }
    t
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{BermanWang, SaneDickinson, Tabulated};

    #[test]
    fn reproduces_the_smooth_models_to_round_off() {
        let sd = SaneDickinson::default();
        let t = CoefficientTable::build(&sd).expect("Sane-Dickinson is smooth");
        // Interpolation error ~1e-16; the rest is the round-off of the monomial form and
        // of the evaluations, a few ulp of C_D ~ 3.5 (ulp 4.4e-16): measured 3.6e-15.
        assert!(t.max_error() < 8e-15, "{:e}", t.max_error());
        let bw = BermanWang::default();
        let t = CoefficientTable::build(&bw).expect("Berman-Wang is smooth");
        assert!(t.max_error() < 8e-15, "{:e}", t.max_error());
        // Off the check grid too: any velocity direction, any magnitude, both branches.
        let t = CoefficientTable::build(&sd).unwrap();
        for k in 0..=10_007 {
            let a = FRAC_PI_2 * k as f64 / 10_007.0;
            for speed in [1e-9, 0.37, 25.0] {
                let (a1, a3) = (speed * a.cos(), speed * a.sin());
                let alpha = f64::atan2(a3, a1);
                let (cl, cd) = t.eval(a1, a3);
                let (el, ed) = (sd.lift(alpha), sd.drag(alpha));
                assert!(
                    (cl - el).abs() < 8e-15 && (cd - ed).abs() < 8e-15,
                    "alpha {a}"
                );
            }
        }
        // The angle itself: atan2 to a few ulp of pi/2 (interpolation ~1e-17, the rest
        // the monomial form's round-off), on and off the check grid, both branches.
        for k in 0..=10_007 {
            let a = FRAC_PI_2 * k as f64 / 10_007.0;
            let (a1, a3) = (a.cos(), a.sin());
            let (_, _, alpha) = t.eval_with_angle(a1, a3);
            assert!((alpha - f64::atan2(a3, a1)).abs() < 2e-15, "alpha {a}");
        }
        // The ends of the range and the branch boundary alpha = 45 deg.
        for (a1, a3) in [(1.0, 0.0), (0.0, 1.0), (2.0, 2.0), (1.0, 1.0 - 1e-16)] {
            let alpha = f64::atan2(a3, a1);
            assert!((t.eval(a1, a3).0 - sd.lift(alpha)).abs() < 8e-15);
            assert!((t.eval(a1, a3).1 - sd.drag(alpha)).abs() < 8e-15);
        }
    }

    #[test]
    fn refuses_what_it_cannot_represent() {
        // A piecewise-linear table has kinks inside pieces: interpolation error ~1e-3.
        let kinked = Tabulated {
            alpha_deg: vec![0.0, 31.0, 90.0],
            lift: vec![0.0, 1.5, 0.0],
            drag: vec![0.2, 1.0, 3.0],
        };
        assert!(CoefficientTable::build(&kinked).is_none());
        // A sinusoid far faster than any coefficient fit: (k h / 2)^8 / 8! is large.
        let fast = SaneDickinson {
            lift_slope: 200.0,
            ..SaneDickinson::default()
        };
        assert!(CoefficientTable::build(&fast).is_none());
    }

    #[test]
    fn chebyshev_monomials_are_right() {
        let t = chebyshev_to_monomial();
        // T_j(cos u) = cos(j u).
        for (j, tj) in t.iter().enumerate() {
            for u in [0.1, 0.7, 2.0, 3.0] {
                let z: f64 = f64::cos(u);
                let v: f64 = tj
                    .iter()
                    .enumerate()
                    .map(|(p, c)| c * z.powi(p as i32))
                    .sum();
                assert!((v - (j as f64 * u).cos()).abs() < 1e-13, "T_{j}");
            }
        }
    }
}
