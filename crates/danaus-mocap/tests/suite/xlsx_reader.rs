//! The .xlsx reader against the CSV reader: the same table written as a minimal workbook
//! (a stored zip of the five SpreadsheetML parts, built here) reads to the same trial.

use danaus_mocap::synthetic::{SyntheticSpec, generate_trial};
use danaus_mocap::xlsx::{MAX_COLUMNS, MAX_ROWS};
use danaus_mocap::{MocapError, parse_vicon_csv, parse_vicon_xlsx, write_vicon_csv};
use danaus_test_support::xlsx::{crc32, xlsx_from_csv, xlsx_with_extra};

#[test]
fn crc32_of_the_check_string() {
    assert_eq!(crc32(b"123456789"), 0xCBF4_3926);
}

#[test]
fn xlsx_reads_to_the_same_trial_as_csv() {
    let mut spec = SyntheticSpec::monarch();
    spec.n_frames = 20;
    let trial = generate_trial(&spec).unwrap();
    let csv = write_vicon_csv(&trial).replace("\r\n", "\n");
    let from_csv = parse_vicon_csv(&csv, "t").unwrap();
    let bytes = xlsx_from_csv(&csv);
    let from_xlsx = parse_vicon_xlsx(&bytes, "t", None).unwrap();
    assert_eq!(from_xlsx, from_csv);
    let named = parse_vicon_xlsx(&bytes, "t", Some("Trajectories")).unwrap();
    assert_eq!(named, from_csv);
    assert!(parse_vicon_xlsx(&bytes, "t", Some("Devices")).is_err());
}

#[test]
fn xlsx_errors_name_the_sheet_row() {
    let mut spec = SyntheticSpec::monarch();
    spec.n_frames = 5;
    let csv = write_vicon_csv(&generate_trial(&spec).unwrap()).replace("\r\n", "\n");
    let mut lines: Vec<String> = csv.lines().map(str::to_string).collect();
    let mut cells: Vec<String> = lines[7].split(',').map(str::to_string).collect();
    cells[4] = "oops".into();
    lines[7] = cells.join(",");
    let bytes = xlsx_from_csv(&lines.join("\n"));
    match parse_vicon_xlsx(&bytes, "bad.xlsx", None) {
        Err(MocapError::NonNumeric { line, column, .. }) => assert_eq!((line, column), (8, 5)),
        other => panic!("{other:?}"),
    }
    assert!(matches!(
        parse_vicon_xlsx(b"not a zip", "x", None),
        Err(MocapError::Format { .. })
    ));
}

/// A cell far out (ALL99000, the 27 KB workbook that took 3.2 GB through a dense range)
/// costs only its own row: the reader reaches it (and, as it follows blank rows without
/// being a section title, refuses it naming its row, rather than dropping it unseen as
/// it once did). Cells beyond the row or column
/// limit are errors naming the limit, before any allocation of that size. (Rows past
/// Excel's 1 048 576, which [`MAX_ROWS`] also guards, calamine rejects itself.)
#[test]
fn far_cells_are_bounded_before_allocation() {
    let mut spec = SyntheticSpec::monarch();
    spec.n_frames = 10;
    let csv = write_vicon_csv(&generate_trial(&spec).unwrap()).replace("\r\n", "\n");
    let plain = parse_vicon_xlsx(&xlsx_from_csv(&csv), "t", None).unwrap();
    assert_eq!(plain.n_frames(), 10);
    let far = xlsx_with_extra(&csv, &[(98_999, 999, "1")]);
    let err = parse_vicon_xlsx(&far, "t", None).unwrap_err();
    assert!(
        matches!(err, MocapError::Format { ref reason, .. } if reason.contains("line 99000")),
        "{err}"
    );
    let err = parse_vicon_xlsx(
        &xlsx_with_extra(&csv, &[(20, MAX_COLUMNS as usize, "1")]),
        "big.xlsx",
        None,
    )
    .unwrap_err();
    assert!(
        matches!(err, MocapError::TooLarge { ref what, limit, .. } if what == "columns" && limit == MAX_COLUMNS as usize),
        "{err}"
    );
    let rows = xlsx_with_extra(&csv, &[(MAX_ROWS as usize, 3, "1")]);
    assert!(matches!(
        parse_vicon_xlsx(&rows, "big.xlsx", None),
        Err(MocapError::Format { .. })
    ));
}
