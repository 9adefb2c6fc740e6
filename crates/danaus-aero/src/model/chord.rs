//! The chord `c(r)` at the span nodes that move with the state (the nodes of a split span,
//! see [`QuasiSteadyModel`](super::QuasiSteadyModel)): a planform's fitted chord polynomial
//! evaluated inline, or any chord function.
//!
//! A polynomial planform (danaus-morphology's sixth-order fits of the measured edges,
//! paper section V.A) has the chord `c(r) = sum_j a_j (r / l)^j` with
//! `a = a_LE - a_TE`. Sampling it through a boxed closure costs a dynamic call and a
//! non-inlined Horner loop per node, several dozen times per right-hand side of the
//! dynamics; here the coefficients are copied once, when the model is built, and the
//! same Horner rule runs inline. The copy is accepted only if it reproduces
//! [`WingPlanform::chord`] bit for bit at probe stations along the whole span, so the
//! loads are exactly those of the closure.

use danaus_morphology::WingPlanform;

use super::ChordFn;

/// Largest polynomial degree kept inline (the Monarch's fits are of degree 6).
const MAX_DEGREE: usize = 15;

/// Probe stations per span (plus both ends) at which the inline polynomial must equal the
/// planform's own chord exactly.
const PROBES: usize = 256;

/// The chord at a span station `r` (m).
#[derive(Clone)]
pub(super) enum Chord {
    /// `c(r) = sum_j a_j (r / l)^j` on `[0, l]` (zero outside), by Horner's rule with the
    /// coefficients `a_0 .. a_degree` (the rest zero and unused).
    Polynomial {
        /// The span `l` (m).
        span: f64,
        /// The coefficients in increasing power of `s = r / l`.
        coefficients: [f64; MAX_DEGREE + 1],
        /// The number of coefficients in use.
        len: usize,
    },
    /// Any chord function.
    Function(ChordFn),
}

impl Chord {
    /// The inline polynomial of a polynomial planform, `None` for other planforms or when
    /// it does not reproduce [`WingPlanform::chord`] exactly.
    pub(super) fn of_planform(planform: &WingPlanform) -> Option<Self> {
        let (le, te) = planform.edge_polynomials()?;
        // The chord polynomial exactly as danaus-morphology forms it from the edges.
        let chord = le.combine(1.0, te, -1.0);
        Self::inline(&chord, planform, |r| planform.chord(r))
    }

    /// The inline leading edge `c_LE(r)` of a polynomial planform, `None` as
    /// [`Self::of_planform`].
    pub(super) fn leading_edge_of(planform: &WingPlanform) -> Option<Self> {
        let (le, _) = planform.edge_polynomials()?;
        Self::inline(le, planform, |r| planform.leading_edge(r))
    }

    /// The polynomial `p(r / l)` inline, if it reproduces `reference` bit for bit.
    fn inline(
        polynomial: &danaus_morphology::polynomial::Polynomial,
        planform: &WingPlanform,
        reference: impl Fn(f64) -> f64,
    ) -> Option<Self> {
        let a = polynomial.coefficients();
        if a.len() > MAX_DEGREE + 1 {
            return None;
        }
        let mut coefficients = [0.0; MAX_DEGREE + 1];
        coefficients[..a.len()].copy_from_slice(a);
        let span = planform.span();
        let inline = Chord::Polynomial {
            span,
            coefficients,
            len: a.len(),
        };
        let exact = (0..=PROBES).all(|k| {
            let r = span * k as f64 / PROBES as f64;
            inline.at(r).to_bits() == reference(r).to_bits()
        });
        exact.then_some(inline)
    }

    /// `c(r)` (m).
    #[inline(always)]
    pub(super) fn at(&self, r: f64) -> f64 {
        match self {
            Chord::Polynomial {
                span,
                coefficients,
                len,
            } => {
                if !(0.0..=*span).contains(&r) {
                    return 0.0;
                }
                let s = r / span;
                coefficients[..*len]
                    .iter()
                    .rev()
                    .fold(0.0, |acc, &a| acc * s + a)
            }
            Chord::Function(f) => f(r),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use danaus_morphology::Insect;
    use std::sync::Arc;

    #[test]
    fn inline_polynomial_is_the_planform_chord_bit_for_bit() {
        let monarch = Insect::monarch();
        let planform = monarch.wing();
        let chord = Chord::of_planform(planform).expect("the Monarch's planform is a polynomial");
        let l = planform.span();
        // Stations off the probe grid too, and outside the span (zero there).
        for k in 0..=1000 {
            let r = l * (k as f64 / 1000.0).powf(1.3);
            assert_eq!(
                chord.at(r).to_bits(),
                planform.chord(r).to_bits(),
                "r = {r}"
            );
        }
        assert_eq!(chord.at(-1e-3), 0.0);
        assert_eq!(chord.at(1.001 * l), 0.0);
    }

    #[test]
    fn non_polynomial_planforms_keep_the_function() {
        let beta = WingPlanform::from_beta(0.05, 1e-3, 0.5, 0.55).unwrap();
        assert!(Chord::of_planform(&beta).is_none());
        let f: ChordFn = Arc::new(|r| 2.0 * r);
        assert_eq!(Chord::Function(f).at(0.25), 0.5);
    }
}
