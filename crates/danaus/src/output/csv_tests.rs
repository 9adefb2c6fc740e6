use super::*;

fn short_trajectory() -> Trajectory {
    let mut s = crate::Scenario::monarch_default();
    s.duration = crate::Duration::Wingbeats(0.3);
    crate::simulate(&s).unwrap()
}

fn to_text(t: &Trajectory) -> String {
    let mut csv = TrajectoryCsv::new(Vec::new(), Path::new("trajectory.csv")).unwrap();
    for s in &t.samples {
        csv.push(s).unwrap();
    }
    String::from_utf8(csv.finish().unwrap()).unwrap()
}

#[test]
fn every_column_is_unique_and_names_its_unit() {
    let mut names: Vec<&str> = COLUMNS.to_vec();
    names.sort_unstable();
    names.dedup();
    assert_eq!(names.len(), COLUMNS.len());
    for c in COLUMNS {
        assert!(Unit::of_column(c).is_some(), "{c} has no unit");
    }
    assert_eq!(
        &COLUMNS[..7],
        ["t_s", "x_m", "y_m", "z_m", "vx_mps", "vy_mps", "vz_mps"]
    );
    assert_eq!(Unit::of_column("downstroke_flag"), Some(Unit::Flag));
    assert_eq!(Unit::of_column("m_right_x_Nm"), Some(Unit::NewtonMetre));
    assert_eq!(Unit::of_column("t"), None);
    assert_eq!(Unit::of_column("_s"), None);
    assert_eq!(Unit::of_column("x_furlong"), None);
    assert_eq!(column_name("vx", Unit::MetrePerSecond), "vx_mps");
}

#[test]
fn rows_read_back_exactly_with_integer_flags() {
    let t = short_trajectory();
    let text = to_text(&t);
    let mut reader = ::csv::Reader::from_reader(text.as_bytes());
    let header: Vec<String> = reader.headers().unwrap().iter().map(String::from).collect();
    assert_eq!(header, COLUMNS);
    let flag = COLUMNS
        .iter()
        .position(|c| *c == "downstroke_flag")
        .unwrap();
    let mut n = 0;
    let mut seen = [false; 2];
    for (rec, s) in reader.records().zip(&t.samples) {
        let rec = rec.unwrap();
        assert_eq!(rec.len(), NCOLUMNS);
        for (i, cell) in row(s).iter().enumerate() {
            match *cell {
                // Shortest round-trip text: the exact f64 comes back.
                Cell::Real(v) => assert_eq!(rec[i].parse::<f64>().unwrap(), v, "{}", COLUMNS[i]),
                Cell::Flag(b) => {
                    assert_eq!(i, flag);
                    assert_eq!(&rec[i], if b { "1" } else { "0" });
                    seen[usize::from(b)] = true;
                }
                _ => unreachable!("trajectory rows hold reals and one flag"),
            }
        }
        n += 1;
    }
    assert_eq!(n, t.samples.len());
    assert_eq!(seen, [true, true], "0.3 wingbeats hold both strokes");
}

#[test]
fn a_non_finite_value_is_refused_with_time_and_column_and_nothing_of_its_row_is_written() {
    let t = short_trajectory();
    let mut bad = t.samples[3];
    bad.right_load.moment.y = f64::NAN;
    let mut csv = TrajectoryCsv::new(Vec::new(), Path::new("trajectory.csv")).unwrap();
    csv.push(&t.samples[0]).unwrap();
    let e = csv.push(&bad).unwrap_err();
    let msg = e.to_string();
    assert!(msg.contains("m_right_y_Nm"), "{msg}");
    assert!(msg.contains(&format!("{:.6}", bad.t)), "{msg}");
    let text = String::from_utf8(csv.finish().unwrap()).unwrap();
    assert_eq!(text.lines().count(), 2, "header and the one good row");
}

#[test]
fn the_table_helper_checks_units_lengths_and_values_and_quotes_text() {
    let p = Path::new("sweep.csv");
    let e = CsvTable::new(Vec::new(), p, &["t_s", "amplitude"]).unwrap_err();
    assert!(e.to_string().contains("sweep.csv") && e.to_string().contains("amplitude"));
    let e = CsvTable::new(Vec::new(), p, &["t_s", "t_s"]).unwrap_err();
    assert!(e.to_string().contains("twice"), "{e}");
    let mut t = CsvTable::new(Vec::new(), p, &["case_count", "name_nd", "x_m"]).unwrap();
    t.write_row(&[Cell::Int(-3), Cell::Text("a, b"), Cell::Real(-1.5e-7)])
        .unwrap();
    let e = t.write_row(&[Cell::Int(1)]).unwrap_err();
    assert!(e.to_string().contains("line 3"), "{e}");
    let e = t
        .write_row(&[Cell::Int(1), Cell::Text("c"), Cell::Real(f64::INFINITY)])
        .unwrap_err();
    assert!(e.to_string().contains("line 3 column x_m"), "{e}");
    let text = String::from_utf8(t.finish().unwrap()).unwrap();
    assert_eq!(text, "case_count,name_nd,x_m\n-3,\"a, b\",-1.5e-7\n");
}
