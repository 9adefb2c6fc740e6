//! Spanwise Gauss-Legendre quadrature and the blade elements built on it.
//!
//! The blade-element integrals of eqs. (24), (26), (27), (38) are `int_0^l f(r) dr`. They
//! are evaluated as `sum_k w_k f(r_k)` at Gauss-Legendre nodes mapped onto `[0, l]`
//! (optionally on several equal panels). Nodes and weights come from danaus-morphology's
//! Gauss-Legendre rule, once, when the model is built; the chord `c(r_k)` is sampled at the same time so evaluation never touches the
//! planform again.

use danaus_morphology::polynomial::gauss_legendre_node;

use crate::AeroError;

/// Largest number of Gauss-Legendre nodes per panel accepted by [`gauss_legendre`] and
/// [`BladeElements`].
pub const MAX_NODES: usize = 256;
/// Largest number of panels accepted by [`BladeElements::composite`].
pub const MAX_PANELS: usize = 4096;

/// The `n`-point Gauss-Legendre rule on `[-1, 1]`: nodes in increasing order and weights.
/// Exact for polynomials of degree `2n - 1`. The nodes and weights are those of
/// [`danaus_morphology::polynomial::gauss_legendre_node`] (the one implementation in the
/// workspace, on `[0, 1]`), mapped by `x = 2 s - 1`.
///
/// # Errors
/// [`AeroError::InvalidNodeCount`] unless `1 <= n <= MAX_NODES`.
pub fn gauss_legendre(n: usize) -> Result<(Vec<f64>, Vec<f64>), AeroError> {
    if n == 0 || n > MAX_NODES {
        return Err(AeroError::InvalidNodeCount {
            field: "nodes",
            value: n,
            max: MAX_NODES,
        });
    }
    let (nodes, weights) = (0..n)
        .map(|i| {
            let (s, w) = gauss_legendre_node(n, i);
            (2.0 * s - 1.0, 2.0 * w)
        })
        .unzip();
    Ok((nodes, weights))
}

/// One blade element: a quadrature node on the span with its weight and chord.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BladeElement {
    /// Distance `r` from the wing root along the span (m), eq. (13) un-normalised.
    pub r: f64,
    /// Quadrature weight (m): the element stands for `weight` metres of span.
    pub weight: f64,
    /// Chord `c(r)` (m).
    pub chord: f64,
}

/// The discretised span: quadrature nodes on `[0, l]` with weights and chords. Built once;
/// [`crate::QuasiSteadyModel`] sums over it without allocating.
#[derive(Debug, Clone, PartialEq)]
pub struct BladeElements {
    span: f64,
    elements: Vec<BladeElement>,
}

impl BladeElements {
    /// `nodes`-point Gauss-Legendre rule on `[0, span]` with the chord sampled from `chord`.
    ///
    /// # Errors
    /// Invalid span, node count, or a negative / non-finite chord at a node.
    pub fn from_chord(
        span: f64,
        nodes: usize,
        chord: impl Fn(f64) -> f64,
    ) -> Result<Self, AeroError> {
        Self::composite(span, 1, nodes, chord)
    }

    /// Composite rule: `[0, span]` cut into `panels` equal panels, each with a
    /// `nodes`-point Gauss-Legendre rule. For planforms with kinks and for reference values.
    ///
    /// # Errors
    /// Invalid span, panel or node count, or a negative / non-finite chord at a node.
    pub fn composite(
        span: f64,
        panels: usize,
        nodes: usize,
        chord: impl Fn(f64) -> f64,
    ) -> Result<Self, AeroError> {
        if !(span.is_finite() && span > 0.0) {
            return Err(AeroError::InvalidSpan { span });
        }
        if panels == 0 || panels > MAX_PANELS {
            return Err(AeroError::InvalidNodeCount {
                field: "panels",
                value: panels,
                max: MAX_PANELS,
            });
        }
        let (x, w) = gauss_legendre(nodes)?;
        let h = span / panels as f64;
        let mut elements = Vec::with_capacity(panels * nodes);
        for p in 0..panels {
            let a = p as f64 * h;
            for (xi, wi) in x.iter().zip(&w) {
                let r = a + 0.5 * h * (xi + 1.0);
                let c = chord(r);
                if !(c.is_finite() && c >= 0.0) {
                    return Err(AeroError::InvalidChord { r, chord: c });
                }
                elements.push(BladeElement {
                    r,
                    weight: 0.5 * h * wi,
                    chord: c,
                });
            }
        }
        Ok(Self { span, elements })
    }

    /// A Gauss-Legendre rule per piece: `pieces` are `(a, b, n)`, the interval `[a, b]` of
    /// the span (`0 <= a < b <= span`, consecutive) with its own `n`-node rule, the chord
    /// sampled from `chord`. For a planform with kinks (contour vertices, measured
    /// stations) or a root offset: each piece is smooth, so each rule converges
    /// geometrically. One piece `(0, span, n)` is [`Self::from_chord`] bit for bit.
    ///
    /// # Errors
    /// Invalid span, an empty or out-of-order piece list, an invalid node count, or a
    /// negative / non-finite chord at a node.
    pub fn piecewise(
        span: f64,
        pieces: &[(f64, f64, usize)],
        chord: impl Fn(f64) -> f64,
    ) -> Result<Self, AeroError> {
        if !(span.is_finite() && span > 0.0) {
            return Err(AeroError::InvalidSpan { span });
        }
        if pieces.is_empty() || pieces.len() > MAX_PANELS {
            return Err(AeroError::InvalidNodeCount {
                field: "panels",
                value: pieces.len(),
                max: MAX_PANELS,
            });
        }
        let mut elements = Vec::new();
        let mut previous = 0.0;
        for &(a, b, n) in pieces {
            if !(a >= previous && b > a && b <= span) {
                return Err(AeroError::InvalidSpan { span: b - a });
            }
            previous = b;
            let (x, w) = gauss_legendre(n)?;
            let h = b - a;
            for (xi, wi) in x.iter().zip(&w) {
                let r = a + 0.5 * h * (xi + 1.0);
                let c = chord(r);
                if !(c.is_finite() && c >= 0.0) {
                    return Err(AeroError::InvalidChord { r, chord: c });
                }
                elements.push(BladeElement {
                    r,
                    weight: 0.5 * h * wi,
                    chord: c,
                });
            }
        }
        Ok(Self { span, elements })
    }

    /// The authors' as-run span sum ([`crate::SpanQuadrature::EqualStations`]): `stations`
    /// equally spaced stations `r_k = k l / (n - 1)` from the root to the tip, both
    /// included, each with the weight `l / (n - 1)`.
    ///
    /// # Errors
    /// [`AeroError::InvalidSpan`]; [`AeroError::InvalidNodeCount`] unless
    /// `2 <= stations <= MAX_NODES`; [`AeroError::InvalidChord`] for a negative or
    /// non-finite chord at a station.
    pub fn equal_stations(
        span: f64,
        stations: usize,
        chord: impl Fn(f64) -> f64,
    ) -> Result<Self, AeroError> {
        Self::equal_stations_from(0.0, span, stations, chord)
    }

    /// [`Self::equal_stations`] on `[root, span]` (a planform with a root offset): the
    /// stations `r_k = root + k (l - root) / (n - 1)`, each with that spacing as weight.
    ///
    /// # Errors
    /// As [`Self::equal_stations`]; [`AeroError::InvalidSpan`] also unless
    /// `0 <= root < span`.
    pub fn equal_stations_from(
        root: f64,
        span: f64,
        stations: usize,
        chord: impl Fn(f64) -> f64,
    ) -> Result<Self, AeroError> {
        if !(span.is_finite() && span > 0.0 && root >= 0.0 && root < span) {
            return Err(AeroError::InvalidSpan { span: span - root });
        }
        if !(2..=MAX_NODES).contains(&stations) {
            return Err(AeroError::InvalidNodeCount {
                field: "stations",
                value: stations,
                max: MAX_NODES,
            });
        }
        let h = (span - root) / (stations - 1) as f64;
        let elements = (0..stations)
            .map(|k| {
                // The last station exactly at the tip, not at (n - 1) h with round-off.
                let r = if k + 1 == stations {
                    span
                } else {
                    root + k as f64 * h
                };
                let c = chord(r);
                if c.is_finite() && c >= 0.0 {
                    Ok(BladeElement {
                        r,
                        weight: h,
                        chord: c,
                    })
                } else {
                    Err(AeroError::InvalidChord { r, chord: c })
                }
            })
            .collect::<Result<Vec<_>, _>>()?;
        Ok(Self { span, elements })
    }

    /// The wing span `l` (m).
    pub fn span(&self) -> f64 {
        self.span
    }

    /// The elements, root to tip.
    pub fn elements(&self) -> &[BladeElement] {
        &self.elements
    }

    /// Number of elements (nodes).
    pub fn len(&self) -> usize {
        self.elements.len()
    }

    /// `true` if there are no elements (never the case for a successfully built value).
    pub fn is_empty(&self) -> bool {
        self.elements.is_empty()
    }

    /// The `k`-th moment of wing area `S_k = int_0^l r^k c(r) dr`, eq. (14), by this rule.
    pub fn area_moment(&self, k: i32) -> f64 {
        self.elements
            .iter()
            .map(|e| e.weight * e.r.powi(k) * e.chord)
            .sum()
    }

    /// The un-normalised virtual-mass moment `int_0^l r^k c(r)^2 dr`; with eqs. (16)-(17)
    /// it equals `v~ r~_k(v)^k c_bar^2 l^(k+1)`.
    pub fn virtual_mass_moment(&self, k: i32) -> f64 {
        self.elements
            .iter()
            .map(|e| e.weight * e.r.powi(k) * e.chord * e.chord)
            .sum()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rule_is_exact_to_degree_2n_minus_1() {
        for n in [1usize, 2, 3, 5, 8, 16, 33, 64] {
            let (x, w) = gauss_legendre(n).unwrap();
            for deg in 0..(2 * n) as i32 {
                let q: f64 = x.iter().zip(&w).map(|(x, w)| w * x.powi(deg)).sum();
                let exact = if deg % 2 == 1 {
                    0.0
                } else {
                    2.0 / (deg as f64 + 1.0)
                };
                assert!((q - exact).abs() < 1e-13, "n={n} deg={deg}: {q} vs {exact}");
            }
            // and not exact at degree 2n (the error term is positive and not tiny for small n)
            if n <= 5 {
                let deg = 2 * n as i32;
                let q: f64 = x.iter().zip(&w).map(|(x, w)| w * x.powi(deg)).sum();
                assert!(2.0 / (deg as f64 + 1.0) - q > 1e-4, "n={n}");
            }
        }
    }

    #[test]
    fn nodes_sorted_interior_and_symmetric() {
        for n in [1usize, 2, 7, 50] {
            let (x, w) = gauss_legendre(n).unwrap();
            for k in 0..n {
                assert!(x[k] > -1.0 && x[k] < 1.0);
                if k > 0 {
                    assert!(x[k] > x[k - 1]);
                }
                // The rule is symmetric about 0 (to the round-off of the [0, 1] mapping).
                assert!((x[k] + x[n - 1 - k]).abs() < 1e-15, "n={n} k={k}");
                assert!((w[k] - w[n - 1 - k]).abs() < 1e-15, "n={n} k={k}");
            }
        }
    }

    #[test]
    fn large_rule_integrates_smooth_function() {
        let (x, w) = gauss_legendre(MAX_NODES).unwrap();
        let q: f64 = x.iter().zip(&w).map(|(x, w)| w * x.exp()).sum();
        assert!((q - (1f64.exp() - (-1f64).exp())).abs() < 1e-13);
    }

    #[test]
    fn bad_counts_and_chords_are_errors() {
        assert!(matches!(
            gauss_legendre(0),
            Err(AeroError::InvalidNodeCount { value: 0, .. })
        ));
        assert!(gauss_legendre(MAX_NODES + 1).is_err());
        assert!(matches!(
            BladeElements::from_chord(-1.0, 4, |_| 1.0),
            Err(AeroError::InvalidSpan { .. })
        ));
        assert!(matches!(
            BladeElements::from_chord(1.0, 4, |r| 0.5 - r),
            Err(AeroError::InvalidChord { .. })
        ));
        assert!(BladeElements::from_chord(1.0, 4, |_| f64::NAN).is_err());
        assert!(BladeElements::composite(1.0, 0, 4, |_| 1.0).is_err());
    }

    #[test]
    fn composite_moments_match_closed_form() {
        // c(r) = 1 + r on [0, 2]: S = 4, S_2 = int r^2 + r^3 = 8/3 + 4.
        let b = BladeElements::composite(2.0, 3, 2, |r| 1.0 + r).unwrap();
        assert_eq!(b.len(), 6);
        assert!((b.area_moment(0) - 4.0).abs() < 1e-14);
        assert!((b.area_moment(2) - (8.0 / 3.0 + 4.0)).abs() < 1e-13);
        // int r (1+r)^2 = int r + 2r^2 + r^3 = 2 + 16/3 + 4
        assert!((b.virtual_mass_moment(1) - (2.0 + 16.0 / 3.0 + 4.0)).abs() < 1e-13);
    }
}
