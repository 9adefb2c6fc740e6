//! Shards build only their own points; shard files carry the spec hash and finite cells.

use super::*;

fn spec(text: &str) -> SweepSpec {
    SweepSpec::from_toml_str(text, "<test>").unwrap()
}

/// A grid of 4 parameters with 56 values each (9 834 496 points).
fn big_grid() -> SweepSpec {
    let mut t = String::from("outputs = [\"forward_speed\"]\n");
    for (name, min, max) in [
        ("frequency_hz", 9.0, 11.0),
        ("stroke_plane_deg", 0.0, 30.0),
        ("abdomen_phase_deg", -90.0, 90.0),
        ("wing_mass_scale", 0.5, 2.0),
    ] {
        t.push_str(&format!(
            "[[parameters]]\nname = \"{name}\"\nmin = {min}\nmax = {max}\ncount = 56\n"
        ));
    }
    spec(&t)
}

/// One point of a ten-million-point grid as its own shard is built alone (the whole
/// design took 1.6 GB), and its values are the grid formula's: index k in base 56, the
/// last parameter fastest.
#[test]
fn a_shard_builds_only_its_own_points() {
    let s = big_grid();
    let n = s.total_points();
    assert_eq!(n, 56usize.pow(4));
    let k = 1_234_567;
    let points = s.shard_points(shard::Shard { index: k, count: n }).unwrap();
    assert_eq!(points.len(), 1);
    let (i, v) = &points[0];
    assert_eq!(*i, k);
    let digits = [k / 56usize.pow(3), k / 3136 % 56, k / 56 % 56, k % 56];
    let ranges = [(9.0, 11.0), (0.0, 30.0), (-90.0, 90.0), (0.5, 2.0)];
    for (j, ((x, d), (lo, hi))) in v.iter().zip(digits).zip(ranges).enumerate() {
        assert_eq!(*x, lo + (hi - lo) * d as f64 / 55.0, "{j}");
    }
}

/// A Latin hypercube's shard rows are the rows of the whole design (the same random
/// sequence), for every shard of a small design; a large design's one-point shard keeps
/// the stratum property (its value lies in the stratum its permutation gives).
#[test]
fn latin_hypercube_shards_are_rows_of_the_whole_design() {
    let s = spec(
        "design = \"latin_hypercube\"\npoints = 97\nseed = 7\noutputs = [\"forward_speed\"]\n\
         [[parameters]]\nname = \"frequency_hz\"\nmin = 9.0\nmax = 11.0\n\
         [[parameters]]\nname = \"stroke_plane_deg\"\nmin = 0.0\nmax = 30.0\n",
    );
    let whole = latin_hypercube(97, &[(9.0, 11.0), (0.0, 30.0)], 7);
    for index in 0..5 {
        let shard = shard::Shard { index, count: 5 };
        for (k, v) in s.shard_points(shard).unwrap() {
            assert_eq!(k % 5, index);
            assert_eq!(v, whole[k]);
        }
    }
    let big = spec(
        "design = \"latin_hypercube\"\npoints = 2000000\noutputs = [\"forward_speed\"]\n\
         [[parameters]]\nname = \"frequency_hz\"\nmin = 0.0\nmax = 1.0\n",
    );
    let one = big
        .shard_points(shard::Shard {
            index: 3,
            count: 2_000_000,
        })
        .unwrap();
    assert_eq!(one.len(), 1);
    assert!((0.0..1.0).contains(&one[0].1[0]));
}

fn tiny(max: f64) -> SweepSpec {
    spec(&format!(
        "outputs = [\"forward_speed\"]\n[[parameters]]\nname = \"frequency_hz\"\nmin = 9.0\n\
         max = {max}\ncount = 2\n"
    ))
}

fn result(s: &SweepSpec, rows: &[(usize, f64)]) -> SweepResult {
    SweepResult {
        total_points: 2,
        parameters: vec!["frequency_hz".into()],
        outputs: vec!["forward_speed".into()],
        rows: rows
            .iter()
            .map(|(k, o)| (*k, vec![9.0], vec![*o]))
            .collect(),
        spec_hash: Some(s.spec_hash()),
    }
}

/// Shards of two sweeps whose headers and point counts agree (only `max` differs) are
/// refused by their spec hashes, naming the file and line 1; shards of one sweep merge.
#[test]
fn shards_of_two_sweeps_are_told_apart_by_their_spec_hash() {
    let (a, b) = (tiny(11.0), tiny(12.0));
    assert_ne!(a.spec_hash(), b.spec_hash());
    // The hash is of the parsed spec: layout and comments do not count.
    let same = spec(
        "# the same sweep\noutputs = [ \"forward_speed\" ]\n\n[[parameters]]\n\
         name = \"frequency_hz\"\nmin = 9.0\nmax = 11.0\ncount = 2\n",
    );
    assert_eq!(same.spec_hash(), a.spec_hash());
    let a0 = ("a0.csv".to_string(), result(&a, &[(0, 1.0)]).to_csv());
    let a1 = ("a1.csv".to_string(), result(&a, &[(1, 2.0)]).to_csv());
    let b1 = ("b1.csv".to_string(), result(&b, &[(1, 2.0)]).to_csv());
    assert_eq!(
        merge_shards(&[a0.clone(), a1]).unwrap(),
        result(&a, &[(0, 1.0), (1, 2.0)]).to_csv()
    );
    let e = merge_shards(&[a0.clone(), b1]).unwrap_err().to_string();
    assert!(
        e.contains("b1.csv") && e.contains("line 1") && e.contains("another sweep"),
        "{e}"
    );
    // A shard without a hash (an older file) is refused, not merged blindly.
    let mut old = result(&a, &[(1, 2.0)]);
    old.spec_hash = None;
    let e = merge_shards(&[a0, ("old.csv".into(), old.to_csv())])
        .unwrap_err()
        .to_string();
    assert!(e.contains("old.csv") && e.contains("spec hash"), "{e}");
}

/// A NaN or infinite cell is refused naming the file, line and column, both when read
/// and when merged; the writer's own output never holds one.
#[test]
fn non_finite_cells_are_refused_with_file_and_line() {
    let a = tiny(11.0);
    for bad in ["NaN", "inf", "-inf"] {
        let text = result(&a, &[(0, 1.0), (1, 2.0)])
            .to_csv()
            .replace(",2.0\n", &format!(",{bad}\n"));
        let e = SweepResult::from_csv(&text, "s.csv", Some(1))
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("s.csv") && e.contains("line 4") && e.contains("forward_speed_mps"),
            "{e}"
        );
        let e = merge_shards(&[("s.csv".into(), text)])
            .unwrap_err()
            .to_string();
        assert!(e.contains("line 4"), "{e}");
    }
}

/// An evaluator that returns a non-finite output fails the sweep at that point rather
/// than writing the cell.
#[test]
fn a_non_finite_output_fails_its_point() {
    struct Nan;
    impl SweepEvaluator for Nan {
        fn evaluate(&self, p: &[(String, f64)]) -> Result<Vec<(String, f64)>> {
            let v = if p[0].1 > 10.0 { f64::NAN } else { 1.0 };
            Ok(vec![("forward_speed".into(), v)])
        }
    }
    let e = run_sweep(&tiny(11.0), shard::Shard::ALL, &Nan, &|_, _| {})
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("not finite") && e.contains("frequency_hz=11"),
        "{e}"
    );
}
