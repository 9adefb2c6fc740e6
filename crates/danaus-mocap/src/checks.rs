//! Plausibility checks of a trial against the body its marker set implies: the thorax
//! spacing (the file's length unit), every marker's distance from the thorax (one marker
//! in another unit), and where the roles sit on the body (swapped roles). Each is a typed
//! error naming the file, the roles and the measured numbers (docs/reliability.md).

use crate::{MarkerSet, MocapError, Result, Trial, Vec3};

/// The median of `values` (the upper one of an even count); `None` if empty.
fn median(values: &mut [f64]) -> Option<f64> {
    if values.is_empty() {
        return None;
    }
    let mid = values.len() / 2;
    let (_, &mut m, _) = values.select_nth_unstable_by(mid, f64::total_cmp);
    Some(m)
}

/// The median distance of the thorax markers over the frames where both are present must
/// lie in the marker set's [`MarkerSet::thorax_spacing`]: a units row that says `m` over
/// millimetres moves it 1000-fold, `cm` 10-fold.
pub(crate) fn check_thorax_spacing(
    trial: &Trial,
    set: &MarkerSet,
    front: usize,
    back: usize,
) -> Result<()> {
    let mut d: Vec<f64> = trial.positions[front]
        .iter()
        .zip(&trial.positions[back])
        .filter_map(|(a, b)| Some((a.as_ref()? - b.as_ref()?).norm()))
        .collect();
    let Some(spacing) = median(&mut d) else {
        return Ok(());
    };
    let [min, max] = set.thorax_spacing;
    if !(min..=max).contains(&spacing) {
        return Err(MocapError::ImplausibleScale {
            source_name: trial.source.clone(),
            front: set.thorax_front.clone(),
            back: set.thorax_back.clone(),
            spacing,
            min,
            max,
        });
    }
    Ok(())
}

/// Every marker of the set that the trial has must lie, in the median over the frames
/// where it and both thorax markers are present, within [`MarkerSet::marker_reach`] of
/// the thorax centre. The thorax spacing check fixes the scale of the thorax markers;
/// this one catches a single marker written in another unit (its coordinates a tenth or
/// a thousandth of the others', so it sits near the lab origin, away from the body).
pub(crate) fn check_marker_reach(
    trial: &Trial,
    set: &MarkerSet,
    front: usize,
    back: usize,
) -> Result<()> {
    let centre: Vec<Option<Vec3>> = trial.positions[front]
        .iter()
        .zip(&trial.positions[back])
        .map(|(a, b)| Some((a.as_ref()? + b.as_ref()?) / 2.0))
        .collect();
    let mut d = Vec::with_capacity(centre.len());
    for (name, role) in set.roles() {
        let Some(m) = trial.marker_index(&name) else {
            continue;
        };
        if m == front || m == back {
            continue;
        }
        d.clear();
        d.extend(
            trial.positions[m]
                .iter()
                .zip(&centre)
                .filter_map(|(p, c)| Some((p.as_ref()? - c.as_ref()?).norm())),
        );
        if let Some(reach) = median(&mut d)
            && reach > set.marker_reach
        {
            return Err(MocapError::Anatomy {
                source_name: trial.source.clone(),
                role: format!("marker {name} ({role})"),
                reason: format!(
                    "its median distance from the thorax centre is {reach:.4} m, beyond the marker set's marker_reach {} m: are its coordinates in another unit than the units row says?",
                    set.marker_reach
                ),
            });
        }
    }
    Ok(())
}

/// Where the markers sit in the thorax frame (`b_x` forward along `T2 -> T1`, `b_y` to
/// the right, `b_z` down), collected per frame by the pipeline.
#[derive(Debug, Default)]
pub(crate) struct BodyOffsets {
    /// `b_x` coordinate of the abdomen markers' midpoint (m): negative, behind.
    pub abdomen_forward: Vec<f64>,
    /// `b_y` coordinate of the right wing markers' centroid (m): positive.
    pub right_lateral: Vec<f64>,
    /// `b_y` coordinate of the left wing markers' centroid (m): negative.
    pub left_lateral: Vec<f64>,
}

impl BodyOffsets {
    /// Records one frame: thorax centre `x`, body axes `b_x`, `b_y` (lab or aligned frame,
    /// the same as the points), abdomen markers and wing markers.
    pub fn push(
        &mut self,
        x: &Vec3,
        bx: &Vec3,
        by: &Vec3,
        abdomen: [&Vec3; 2],
        right: &[Vec3],
        left: &[Vec3],
    ) {
        let centroid = |v: &[Vec3]| v.iter().sum::<Vec3>() / v.len() as f64;
        self.abdomen_forward
            .push(((abdomen[0] + abdomen[1]) / 2.0 - x).dot(bx));
        self.right_lateral.push((centroid(right) - x).dot(by));
        self.left_lateral.push((centroid(left) - x).dot(by));
    }

    /// The abdomen behind the thorax, the right wing on the right, the left on the left,
    /// each in the median over the frames. A flapping wing never crosses the body's
    /// sagittal plane (its markers stay on their side through the stroke, touching it at
    /// most at the dorsal clap), and the abdomen hangs behind the thorax at any pitch
    /// below 90 deg, so the medians have a definite sign whatever the wingbeat phase.
    pub fn check(mut self, source_name: &str, set: &MarkerSet) -> Result<()> {
        let err = |role: &str, reason: String| MocapError::Anatomy {
            source_name: source_name.to_string(),
            role: role.to_string(),
            reason,
        };
        let mm = |v: f64| v * 1e3;
        if let Some(a) = median(&mut self.abdomen_forward)
            && a >= 0.0
        {
            return Err(err(
                "thorax_front/thorax_back",
                format!(
                    "the abdomen markers {:?} lie {:.2} mm ahead of the thorax centre along {} - {} (median), not behind it: are {} and {} swapped?",
                    set.abdomen,
                    mm(a),
                    set.thorax_front,
                    set.thorax_back,
                    set.thorax_front,
                    set.thorax_back
                ),
            ));
        }
        let right = median(&mut self.right_lateral);
        let left = median(&mut self.left_lateral);
        if let (Some(r), Some(l)) = (right, left)
            && !(r > 0.0 && l < 0.0)
        {
            let side = |v: f64| if v > 0.0 { "right" } else { "left" };
            return Err(err(
                "right_wing/left_wing",
                format!(
                    "the right_wing markers {:?} lie on the body's {} ({:.2} mm, median) and the left_wing markers {:?} on its {} ({:.2} mm): {}",
                    set.right_wing,
                    side(r),
                    mm(r),
                    set.left_wing,
                    side(l),
                    mm(l),
                    if r < 0.0 && l > 0.0 {
                        "are the wings swapped (or the lab's vertical axis the other way)?"
                    } else {
                        "both wings' markers on one side"
                    }
                ),
            ));
        }
        Ok(())
    }
}
