//! The span's discretisation: its static pieces (the root offset, the planform's
//! breakpoints, the tip), each with its own Gauss-Legendre rule, and the node loop that
//! cuts the pieces again where `U1` or `U3` changes sign (see
//! [`QuasiSteadyModel`](super::QuasiSteadyModel)).
//!
//! A planform whose edges have kinks (a contour's vertices, the stations of a measured
//! planform's piecewise cubics) gives integrands that are only piecewise smooth: one Gauss
//! rule over the whole span then converges algebraically. Cut at the breakpoints, every
//! piece is smooth and its rule converges geometrically. A root offset `r_0 > 0` (the
//! first station of a measured planform, the smallest `r` of a contour) starts the first
//! piece there: the wing does not exist between the hinge and `r_0`.

use super::{Chord, ChordFn, QuasiSteadyModel};
use crate::quadrature::MAX_NODES;
use crate::velocity::ChordVelocity;
use crate::{
    AeroError, AeroOptions, BladeElement, BladeElements, CoefficientModel, ForceCoefficients,
    SpanQuadrature, gauss_legendre,
};
use std::ops::Range;

/// One static piece `[a, b]` of the span.
#[derive(Clone, Debug)]
pub(super) struct Piece {
    a: f64,
    b: f64,
    /// Index of its rule in `rules`.
    rule: usize,
    /// Its nodes in `elements`.
    elements: Range<usize>,
}

/// The node counts of the pieces between consecutive `breaks` (zero-length pieces
/// dropped): `nodes` for a single piece, else `max(2, ceil(nodes h_k / (l - r_0)))`
/// (at most [`MAX_NODES`]), so that the total is about `nodes` plus two per piece and
/// every piece integrates a cubic exactly.
fn allocate(breaks: &[f64], nodes: usize) -> Vec<(f64, f64, usize)> {
    let pieces: Vec<(f64, f64)> = breaks
        .windows(2)
        .filter(|w| w[1] > w[0])
        .map(|w| (w[0], w[1]))
        .collect();
    if pieces.len() == 1 {
        return vec![(pieces[0].0, pieces[0].1, nodes)];
    }
    let total = breaks[breaks.len() - 1] - breaks[0];
    pieces
        .into_iter()
        .map(|(a, b)| {
            let n = ((nodes as f64) * (b - a) / total).ceil() as usize;
            (a, b, n.clamp(2, MAX_NODES))
        })
        .collect()
}

impl QuasiSteadyModel<CoefficientModel> {
    /// The model on the span `[breaks[0], l]` cut at `breaks` (root offset first, tip last),
    /// with the chord function kept for the state-dependent split.
    pub(super) fn build(
        span: f64,
        breaks: &[f64],
        chord: ChordFn,
        air_density: f64,
        options: AeroOptions,
    ) -> Result<Self, AeroError> {
        options.validate()?;
        let root = breaks[0];
        if options.span_quadrature == SpanQuadrature::EqualStations {
            // A plain sum over fixed stations: never split, so no chord function kept.
            let elements = BladeElements::equal_stations_from(root, span, options.nodes, &*chord)?;
            return Self::from_elements(elements, air_density, options);
        }
        let spec = allocate(breaks, options.nodes);
        let elements = BladeElements::piecewise(span, &spec, &*chord)?;
        let mut model = Self::from_elements(elements, air_density, options)?;
        let mut start = 0;
        for &(a, b, n) in &spec {
            let rule = match model.rules.iter().position(|r| r.len() == n) {
                Some(k) => k,
                None => {
                    let (x, w) = gauss_legendre(n)?;
                    model
                        .rules
                        .push(x.into_iter().map(|x| x + 1.0).zip(w).collect());
                    model.rules.len() - 1
                }
            };
            model.pieces.push(Piece {
                a,
                b,
                rule,
                elements: start..start + n,
            });
            start += n;
        }
        model.chord = Some(Chord::Function(chord));
        Ok(model)
    }

    /// Use the planform's leading edge `edge` at the elements and at the state-dependent
    /// nodes (instead of `x0 c`).
    pub(super) fn set_leading_edge(&mut self, edge: Chord) {
        self.leading = self
            .elements
            .elements()
            .iter()
            .map(|e| edge.at(e.r))
            .collect();
        self.added_mass_moments =
            super::added_mass::AddedMassMoments::new(self.elements.elements(), &self.leading);
        self.edge = Some(edge);
    }
}

/// `f(r, weight, chord, c_LE)` at the fixed elements `range` (`c_LE` only with `LE`).
#[inline(always)]
fn fixed<const LE: bool>(
    elements: &[BladeElement],
    leading: &[f64],
    range: Range<usize>,
    f: &mut impl FnMut(f64, f64, f64, f64),
) {
    for k in range {
        let e = &elements[k];
        f(e.r, e.weight, e.chord, if LE { leading[k] } else { 0.0 });
    }
}

impl<C: ForceCoefficients> QuasiSteadyModel<C> {
    /// The leading edge `c_LE` (m) at a state-dependent node `r` of chord `c`.
    #[inline(always)]
    pub(super) fn leading_edge_at(&self, r: f64, c: f64) -> f64 {
        match &self.edge {
            Some(edge) => edge.at(r),
            None => self.options.pitch_axis * c,
        }
    }

    /// Call `f(r, weight, chord, c_LE)` for every quadrature node of this state's span
    /// discretisation (split at the sign changes of `U1`, `U3` when enabled). `c_LE` is
    /// evaluated only with `LE` (else 0). No allocation.
    #[inline]
    pub(super) fn for_each_node<const LE: bool>(
        &self,
        field: &ChordVelocity,
        mut f: impl FnMut(f64, f64, f64, f64),
    ) {
        let elements = self.elements.elements();
        // With twist the sign changes of the element-frame U are not the affine roots below.
        if let (true, 0.0, Some(chord)) = (self.options.split_span, self.twist, &self.chord) {
            let mut roots = [f64::NAN; 2];
            for (k, (a, b)) in [(field.u0.x, field.u1.x), (field.u0.z, field.u1.z)]
                .into_iter()
                .enumerate()
            {
                if b != 0.0 {
                    roots[k] = -a / b;
                }
            }
            for piece in &self.pieces {
                let (a, b) = (piece.a, piece.b);
                let mut cuts = [a, b, b, b];
                let mut count = 1;
                for r in roots {
                    if r > a && r < b {
                        cuts[count] = r;
                        count += 1;
                    }
                }
                if count == 1 {
                    fixed::<LE>(elements, &self.leading, piece.elements.clone(), &mut f);
                    continue;
                }
                if count == 3 && cuts[1] > cuts[2] {
                    cuts.swap(1, 2);
                }
                let rule = &self.rules[piece.rule];
                for k in 0..count {
                    let (a, b) = (cuts[k], cuts[k + 1]);
                    let len = b - a;
                    if len <= 0.0 {
                        continue;
                    }
                    let half = 0.5 * len;
                    for &(x1, w) in rule {
                        let r = a + half * x1;
                        let c = chord.at(r).max(0.0);
                        let le = if LE { self.leading_edge_at(r, c) } else { 0.0 };
                        f(r, half * w, c, le);
                    }
                }
            }
            return;
        }
        fixed::<LE>(elements, &self.leading, 0..elements.len(), &mut f);
    }
}
